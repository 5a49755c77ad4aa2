/// @file
/// hyperarm/version.hpp — the library's version, CMake's project() version (the one version of
/// the package: `hyperarm --version`, `hyperarm.__version__`, the "version" of every summary.json).
///
///   std::string v = hyperarm::version();  // "0.1.0"
#pragma once

namespace hyperarm {

/// The version of the library as "major.minor.patch", from the CMake project().
const char* version();

}  // namespace hyperarm
