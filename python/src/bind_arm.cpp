// The Python bindings: the closed loop stepped from outside (hyperarm/arm.hpp), for laws and
// policies of one's own and the environments of hyperarm.env.
#include "common.hpp"
#include "hyperarm/coupled.hpp"
#include "hyperarm/arm.hpp"
#include "hyperarm/environment.hpp"

namespace hyperarm::python {

OwnedReading OwnedReading::of(const LawReading& r) {
  auto copy = [&r](const double* p) {
    return p ? std::vector<double>(p, p + r.nodes) : std::vector<double>{};
  };
  return {r.t, r.y, copy(r.estimate), copy(r.estimate_rate), copy(r.state), copy(r.rate)};
}

LawReading OwnedReading::view() const {
  auto ptr = [](const std::vector<double>& v) { return v.empty() ? nullptr : v.data(); };
  return {t, y, ptr(estimate), static_cast<int>(estimate.size()), ptr(estimate_rate), ptr(state), ptr(rate)};
}

UserLaw user_law_from(const py::object& law) {
  if (py::isinstance<PyLaw>(law)) return law.cast<const PyLaw&>().law;
  if (!PyCallable_Check(law.ptr()))
    throw py::type_error("law must be a callable law(reading) -> torque or a hyperarm.Law");
  auto h = hold(law.cast<py::function>());
  return [h](const LawReading& r) {
    py::gil_scoped_acquire gil;
    const py::object v = (*h)(OwnedReading::of(r));
    try {
      return v.cast<double>();
    } catch (const py::cast_error&) {
      throw std::invalid_argument("law must return a real number, got " +
                                  std::string(py::str(py::type::of(v).attr("__name__"))));
    }
  };
}

namespace {
// The segments of an arm from a Scenario (its arm), one SegmentSpec, or a list of them.
std::vector<SegmentSpec> segments_from(const py::object& s) {
  if (py::isinstance<config::Scenario>(s)) {
    const auto& sc = s.cast<const config::Scenario&>();
    return sc.arm.empty() ? std::vector<SegmentSpec>{sc.segment} : sc.arm;
  }
  if (py::isinstance<SegmentSpec>(s)) return {s.cast<SegmentSpec>()};
  std::vector<SegmentSpec> out;
  for (const auto& x : s) {
    if (!py::isinstance<SegmentSpec>(x))
      throw std::invalid_argument("segments must be a Scenario, a SegmentSpec or a list of SegmentSpec");
    out.push_back(x.cast<SegmentSpec>());
  }
  return out;
}
// One torque per segment from a number or a 1-D array.
std::vector<double> torques_from(const py::handle& tau) {
  if (py::isinstance<py::float_>(tau) || py::isinstance<py::int_>(tau)) return {tau.cast<double>()};
  return real_vector(tau, "tau");
}
py::array_t<double> vec(const std::vector<double>& v) { return as_array(v); }
// The arm's backbone from its segments' profiles (closed_loop.hpp), for render().
void bind_backbone(py::module_& m) {
  def(
      m, "backbone",
      [](const std::vector<std::vector<double>>& profiles, const std::vector<double>& lengths) {
        return backbone(profiles, lengths);
      },
      py::arg("profiles"), py::arg("lengths"));
}
// The environments' options as keywords (EnvOptions' table), named as written.
EnvOptions env_options(const py::kwargs& kw, const std::string& call) {
  return options_from(kw, table_options<EnvOptions>(), EnvOptions{}, call);
}
std::optional<std::uint64_t> seed_from(const py::object& seed) {
  if (seed.is_none()) return std::nullopt;
  if (!py::isinstance<py::int_>(seed) || py::isinstance<py::bool_>(seed))
    throw py::type_error("seed must be an int or None");
  const py::int_ v = seed.cast<py::int_>();
  if (v < py::int_(0) || v >= py::int_(py::module_::import("builtins").attr("pow")(2, 64)))
    throw FieldError("seed", "must be in [0, 2**64), got " + py::str(static_cast<const py::handle&>(v)).cast<std::string>());
  return v.cast<std::uint64_t>();
}
// A C-contiguous float64 array of exactly `shape`, or a ValueError naming `name`.
py::array_t<double, py::array::c_style | py::array::forcecast> exact_array(const py::handle& v,
                                                                           std::vector<py::ssize_t> shape,
                                                                           const char* name) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(real_array(v, name));
  if (!a) throw std::invalid_argument(std::string(name) + " must be an array of numbers");
  bool same = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t i = 0; same && i < shape.size(); ++i) same = a.shape(i) == shape[i];
  if (!same) {
    std::string want, got;
    for (auto d : shape) want += (want.empty() ? "" : ", ") + std::to_string(d);
    for (py::ssize_t i = 0; i < a.ndim(); ++i) got += (got.empty() ? "" : ", ") + std::to_string(a.shape(i));
    if (shape.size() == 1) want += ",";
    if (a.ndim() == 1) got += ",";
    throw std::invalid_argument(std::string(name) + " must have shape (" + want + "), got (" + got + ")");
  }
  return a;
}

void bind_env(py::module_& m) {
  py::class_<ArmEnv, std::shared_ptr<ArmEnv>> e(
      m, "ArmEnvCore",
      D("ArmEnv", "One arm as an environment (environment.hpp); hyperarm.ArmEnv gives it the gymnasium API"));
  e.def(py::init([](const py::object& segments, const py::kwargs& kw) {
          const EnvOptions o = env_options(kw, "ArmEnv");
          std::vector<SegmentSpec> segs = segments_from(segments);
          py::gil_scoped_release release;
          return std::make_shared<ArmEnv>(std::move(segs), o);
        }),
        py::arg("segments"))
      .def_property_readonly("observation_size", &ArmEnv::observation_size)
      .def_property_readonly("action_size", &ArmEnv::action_size)
      .def_property_readonly("done", &ArmEnv::done)
      .def_property_readonly("observe", [](const ArmEnv& x) { return to_string(x.options().observe); })
      .def_property_readonly("arm", &ArmEnv::arm, py::return_value_policy::reference_internal)
      .def("observation_layout", &ArmEnv::observation_layout, py::arg("segment"),
           "(offset, sensors, nodes) of a segment's block in the observation")
      .def("truth", &ArmEnv::truth, py::arg("i") = 0, "the episode's true plant of segment i")
      .def(
          "reset",
          [](ArmEnv& x, const py::object& seed, const py::object& q0) {
            std::vector<std::vector<double>> profiles;
            if (!q0.is_none())
              for (const auto& p : q0) profiles.push_back(real_vector(p, "q0[i]"));
            py::array_t<double> obs(x.observation_size());
            x.reset(seed_from(seed), obs.mutable_data(), profiles);
            return obs;
          },
          py::arg("seed") = py::none(), py::arg("q0") = py::none(),
          "a new episode; returns its first observation")
      .def(
          "step",
          [](ArmEnv& x, const py::handle& action) {
            const auto a = exact_array(action, {x.action_size()}, "action");
            py::array_t<double> obs(x.observation_size());
            const EnvStep r = x.step(a.data(), obs.mutable_data());
            return py::make_tuple(std::move(obs), r.reward, r.terminated, r.truncated);
          },
          py::arg("action"), "one period: (observation, reward, terminated, truncated)");
}

void bind_vector_env(py::module_& m) {
  py::class_<VectorArmEnv, std::shared_ptr<VectorArmEnv>> v(
      m, "VectorArmEnvCore",
      D("VectorArmEnv", "Independent arms stepped together on threads (environment.hpp)"));
  v.def(py::init([](const py::object& segments, int num_envs, int threads, const py::kwargs& kw) {
          const EnvOptions o = env_options(kw, "VectorArmEnv");
          std::vector<SegmentSpec> segs = segments_from(segments);
          py::gil_scoped_release release;
          return std::make_shared<VectorArmEnv>(segs, num_envs, o, threads);
        }),
        py::arg("segments"), py::arg("num_envs"), py::arg("threads") = 0)
      .def_property_readonly("num_envs", &VectorArmEnv::num_envs)
      .def_property_readonly("threads", &VectorArmEnv::threads)
      .def("env", &VectorArmEnv::env, py::arg("k"), py::return_value_policy::reference_internal)
      .def(
          "reset",
          [](VectorArmEnv& x, const py::object& seed) {
            py::array_t<double> obs({x.num_envs(), x.env(0).observation_size()});
            double* o = obs.mutable_data();
            const auto s = seed_from(seed);
            py::gil_scoped_release release;
            x.reset(s, o);
            return obs;
          },
          py::arg("seed") = py::none())
      .def(
          "step",
          [](VectorArmEnv& x, const py::handle& actions) {
            const py::ssize_t B = x.num_envs();
            const auto a = exact_array(actions, {B, x.env(0).action_size()}, "actions");
            py::array_t<double> obs({B, static_cast<py::ssize_t>(x.env(0).observation_size())});
            py::array_t<double> rewards(B);
            py::array_t<bool> terminated(B), truncated(B);
            {
              double* o = obs.mutable_data();
              double* r = rewards.mutable_data();
              bool* te = terminated.mutable_data();
              bool* tr = truncated.mutable_data();
              py::gil_scoped_release release;
              x.step(a.data(), o, r, te, tr);
            }
            return py::make_tuple(std::move(obs), std::move(rewards), std::move(terminated),
                                  std::move(truncated));
          },
          py::arg("actions"), "every arm one period: (observations, rewards, terminated, truncated)")
      .def(
          "final_observation",
          [](const VectorArmEnv& x, int k) -> py::object {
            const auto& f = x.final_observation(k);
            if (f.empty()) return py::none();
            return as_array(f);
          },
          py::arg("k"));
}
}  // namespace

// LawReading (a copy of its arrays) and Law (a UserLaw callable from Python).
void init_laws(py::module_& m) {
  py::class_<OwnedReading>(m, "LawReading",
                           D("LawReading", "What a law of one's own receives at a sample (closed_loop.hpp)"))
      .def(py::init([](double t, const py::object& y, const py::object& estimate,
                       const py::object& estimate_rate, const py::object& state, const py::object& rate) {
             OwnedReading r;
             r.t = t;
             const std::vector<double> yy = real_vector(y, "y");
             if (yy.size() < 2 || yy.size() > 3)
               throw FieldError("y", "must hold y0, yl and perhaps the tip rate");
             r.y = {yy[0], yy[1], yy.size() == 3 ? yy[2] : 0.0};
             auto opt = [](const py::object& v, const char* name) {
               return v.is_none() ? std::vector<double>{} : real_vector(v, name);
             };
             r.estimate = opt(estimate, "estimate");
             r.estimate_rate = opt(estimate_rate, "estimate_rate");
             r.state = opt(state, "state");
             r.rate = opt(rate, "rate");
             for (const auto* v : {&r.estimate_rate, &r.state, &r.rate})
               if (!v->empty() && !r.estimate.empty() && v->size() != r.estimate.size())
                 throw std::invalid_argument("LawReading: the arrays must have one length");
             return r;
           }),
           py::arg("t"), py::arg("y"), py::arg("estimate") = py::none(),
           py::arg("estimate_rate") = py::none(), py::arg("state") = py::none(), py::arg("rate") = py::none())
      .def_readonly("t", &OwnedReading::t, "the sample's time [s]")
      .def_property_readonly(
          "y",
          [](const OwnedReading& r) {
            return as_array(std::vector<double>{r.y.y0, r.y.yl, r.y.yl_rate});
          },
          "[y0, yl, tip rate]")
      .def_property_readonly("y0", [](const OwnedReading& r) { return r.y.y0; })
      .def_property_readonly("yl", [](const OwnedReading& r) { return r.y.yl; })
      .def_property_readonly("yl_rate", [](const OwnedReading& r) { return r.y.yl_rate; })
      .def_property_readonly(
          "estimate", [](const OwnedReading& r) { return as_array(r.estimate); },
          "the observer's q^ at the nodes")
      .def_property_readonly(
          "estimate_rate", [](const OwnedReading& r) { return as_array(r.estimate_rate); },
          "the observer's q^_t at the nodes")
      .def_property_readonly(
          "state", [](const OwnedReading& r) { return as_array(r.state); },
          "the true q at the nodes (a real arm has no such reading)")
      .def_property_readonly(
          "rate", [](const OwnedReading& r) { return as_array(r.rate); }, "the true q_t at the nodes");
  py::class_<PyLaw>(m, "Law", D("Law", "A built-in law as a law of one's own: law(reading) -> torque"))
      .def(
          "__call__", [](const PyLaw& l, const OwnedReading& r) { return l.law(r.view()); },
          py::arg("reading"))
      .def_readonly("name", &PyLaw::name)
      .def("__repr__", [](const PyLaw& l) { return "Law('" + l.name + "')"; });
}

namespace {
// The arm's read-outs: sensors, the built-in law, states, readings, feedback, weights.
void bind_readouts(py::class_<ArmSimulation, std::shared_ptr<ArmSimulation>>& a) {
  a.def_property_readonly(
       "sensors",
       [](const ArmSimulation& s) {
         py::array_t<double> out({static_cast<py::ssize_t>(s.segments()), py::ssize_t{3}});
         auto o = out.mutable_unchecked<2>();
         for (int i = 0; i < s.segments(); ++i) {
           o(i, 0) = s.sensors()[i].y0;
           o(i, 1) = s.sensors()[i].yl;
           o(i, 2) = s.sensors()[i].yl_rate;
         }
         return out;
       },
       "(segments, 3): y0, yl and the tip rate of each segment at this sample")
      .def(
          "builtin_torques", [](const ArmSimulation& s) { return vec(s.builtin_torques()); },
          "the built-in law's torque of each segment at this sample")
      .def_property_readonly("applied_torques",
                             [](const ArmSimulation& s) { return vec(s.applied_torques()); })
      .def(
          "state", [](const ArmSimulation& s, int i) { return vec(s.state(i)); }, py::arg("i") = 0,
          "q(t, s_j) of segment i")
      .def(
          "velocity", [](const ArmSimulation& s, int i) { return vec(s.velocity(i)); }, py::arg("i") = 0)
      .def(
          "estimate", [](const ArmSimulation& s, int i) { return vec(s.estimate(i)); }, py::arg("i") = 0,
          "the observer's q^(t, s_j) of segment i")
      .def(
          "reference", [](const ArmSimulation& s, int i) { return vec(s.reference(i)); }, py::arg("i") = 0)
      .def(
          "feedback",
          [](const ArmSimulation& s, int i) {
            const ClosedLoop& l = s.loop(i);
            return py::make_tuple(as_array(Eigen::VectorXd(l.law_x().transpose())),
                                  as_array(Eigen::VectorXd(l.law_y().transpose())), l.law_offset());
          },
          py::arg("i") = 0, "segment i's law tau = K_x x + K_y y + tau_0 as (K_x, K_y, tau_0)")
      .def(
          "weights", [](const ArmSimulation& s, int i) { return vec(s.loop(i).weights()); }, py::arg("i") = 0,
          "the quadrature weights of segment i's grid (its norms, the reward's)")
      .def(
          "reading", [](const ArmSimulation& s, int i) { return OwnedReading::of(s.reading(i)); },
          py::arg("i") = 0, "what a law of one's own receives from segment i at this sample (a LawReading)");
}

}  // namespace

// Segments in series as one backbone (coupled.hpp).
void bind_coupled(py::module_& m) {
  py::class_<CoupledPlant>(m, "CoupledPlant", D("CoupledPlant"))
      .def_property_readonly("scheme", [](const CoupledPlant& p) { return to_string(p.scheme); })
      .def_property_readonly("base", [](const CoupledPlant& p) { return to_string(p.base); })
      .def_property_readonly(
          "S", [](const CoupledPlant& p) { return as_array(p.S); }, "the nodes' arc length")
      .def_readonly("first", &CoupledPlant::first, "node index of segment i's base; the last, the arm's tip")
      .def_readonly("unknowns", &CoupledPlant::unknowns, "the nodes carrying theta")
      .def_property_readonly("segments", &CoupledPlant::segments)
      .def_property_readonly(
          "A", [](const CoupledPlant& p) { return as_matrix(Eigen::MatrixXd(p.A)); }, "x' = A x + B tau")
      .def_property_readonly(
          "B", [](const CoupledPlant& p) { return as_matrix(p.B); }, "the couples' columns")
      .def_property_readonly(
          "C", [](const CoupledPlant& p) { return as_matrix(p.C); }, "y0, yl of each segment")
      .def_property_readonly(
          "mass", [](const CoupledPlant& p) { return as_array(p.mass); }, "the lumped masses");
  def(
      m, "coupled_plant",
      [](const std::vector<PlantCoefficients>& segments, const std::string& scheme, int N,
         const std::string& base) {
        return coupled_plant(segments, parse_enum<SpaceScheme>(scheme, "scheme"), N,
                             parse_enum<ArmBase>(base, "base"));
      },
      py::arg("segments"), py::arg("scheme") = "finite_difference", py::arg("N") = 32,
      py::arg("base") = "free",
      "segments in series as one backbone (each PlantCoefficients from the arm's base): x' = A x + B tau");
  def(
      m, "coupled_spectrum", [](const CoupledPlant& p) { return coupled_spectrum(p); }, py::arg("plant"),
      "the eigenvalues of the coupled plant's A, by real part, largest first");
  def(
      m, "coupled_steady_shape",
      [](const CoupledPlant& p, const Eigen::VectorXd& tau) {
        return as_array(coupled_steady_shape(p, tau));
      },
      py::arg("plant"), py::arg("tau"), "theta at every node under constant couples (one per segment)");
  bind_result<CoupledLoopSpectrum>(m, "CoupledLoopSpectrum", D("CoupledLoopSpectrum"));
  def(
      m, "coupled_loop_spectrum",
      [](const py::object& segments, const std::string& base, const std::string& design, double tolerance) {
        const std::vector<SegmentSpec> segs = segments_from(segments);
        const ArmBase b = parse_enum<ArmBase>(base, "base");
        const ArmDesign d = parse_enum<ArmDesign>(design, "design");
        py::gil_scoped_release release;
        return coupled_loop_spectrum(segs, b, d, tolerance);
      },
      py::arg("segments"), py::arg("base") = "free", py::arg("design") = "coupled",
      py::arg("tolerance") = 1e-3,
      "the arm's loop: design 'coupled' (the cascade that cancels the joints' moments) or 'independent' "
      "(every segment's own design) closed around the coupled plant");
}

void bind_coupled_time(py::module_& m) {
  bind_result<CoupledLoopResponse>(m, "CoupledLoopResponse", D("CoupledLoopResponse"));
  def(
      m, "coupled_loop_response",
      [](const py::object& segments, const std::string& base, const std::string& design, double T,
         int samples) {
        const std::vector<SegmentSpec> segs = segments_from(segments);
        const ArmBase b = parse_enum<ArmBase>(base, "base");
        const ArmDesign d = parse_enum<ArmDesign>(design, "design");
        py::gil_scoped_release release;
        return coupled_loop_response(segs, b, d, T, samples);
      },
      py::arg("segments"), py::arg("base") = "free", py::arg("design") = "coupled", py::arg("T") = 20.0,
      py::arg("samples") = 400,
      "the arm's loop in time from a smooth shape at rest, the observers from zero (stepped exactly)");
  bind_result<CoupledLoopRadius>(m, "CoupledLoopRadius", D("CoupledLoopRadius"));
  def(
      m, "coupled_loop_radius",
      [](const py::object& segments, const std::string& base, const std::string& design, double r_max,
         double tolerance) {
        const std::vector<SegmentSpec> segs = segments_from(segments);
        const ArmBase b = parse_enum<ArmBase>(base, "base");
        const ArmDesign d = parse_enum<ArmDesign>(design, "design");
        py::gil_scoped_release release;
        return coupled_loop_radius(segs, b, d, r_max, tolerance);
      },
      py::arg("segments"), py::arg("base") = "free", py::arg("design") = "coupled", py::arg("r_max") = 0.5,
      py::arg("tolerance") = 1e-3,
      "the arm's radius for a model error its segments share (the box's corners)");
}

void init_arm(py::module_& m) {
  bind_coupled_time(m);
  bind_coupled(m);
  py::class_<ArmSimulation, std::shared_ptr<ArmSimulation>> a(
      m, "ArmSimulation",
      D("ArmSimulation",
        "An arm stepped one sample period at a time under torques of one's own: "
        "ArmSimulation(scenario_or_segments, sample_period=0.01, dt=0.0); reset(seed); "
        "step(tau)"));
  a.def(py::init([](const py::object& segments, double sample_period, double dt) {
          const ArmOptions o{.sample_period = sample_period, .dt = dt};
          o.validate("");  // named as the keyword ("sample_period must be > 0")
          std::vector<SegmentSpec> segs = segments_from(segments);
          py::gil_scoped_release release;
          return std::make_shared<ArmSimulation>(std::move(segs), o);
        }),
        py::arg("segments"), py::arg("sample_period") = ArmOptions{}.sample_period,
        py::arg("dt") = ArmOptions{}.dt)
      .def_property_readonly("ok", &ArmSimulation::ok)
      .def_property_readonly("success", &ArmSimulation::ok)
      .def_property_readonly("status", [](const ArmSimulation& s) { return to_string(s.status()); })
      .def_property_readonly("message", &ArmSimulation::message)
      .def_property_readonly("segments", &ArmSimulation::segments)
      .def_property_readonly("t", &ArmSimulation::time)
      .def_property_readonly("periods", &ArmSimulation::periods)
      .def_property_readonly("sample_period",
                             [](const ArmSimulation& s) { return s.options().sample_period; })
      .def(
          "reset",
          [](ArmSimulation& s, unsigned long long seed, const py::object& q0) {
            std::vector<std::vector<double>> profiles;
            if (!q0.is_none())
              for (const auto& p : q0) profiles.push_back(real_vector(p, "q0[i]"));
            s.reset(seed, profiles);
          },
          py::arg("seed") = 1, py::arg("q0") = py::none(),
          "back to t = 0 (q0: one nodal profile per segment, at rest; None = the scenario's shape)")
      .def(
          "step", [](ArmSimulation& s, const py::object& tau) { s.step(torques_from(tau)); }, py::arg("tau"),
          "one sample period with tau[i] held on segment i");
  bind_readouts(a);
  a.def("__repr__", [](const ArmSimulation& s) {
    return "ArmSimulation(status='" + to_string(s.status()) + "', segments=" + std::to_string(s.segments()) +
           ", t=" + format_number(s.time()) + ", sample_period=" + format_number(s.options().sample_period) +
           ")";
  });
  bind_backbone(m);
  bind_env(m);
  bind_vector_env(m);
}

}  // namespace hyperarm::python
