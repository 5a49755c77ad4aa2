// The Python bindings: fields and Goursat problems.
#include "common.hpp"

namespace hyperarm::python {

namespace {

// Samples and the coefficient fields Field2, Field1.
void bind_fields(py::module_& m) {
  py::class_<UniformSamples>(m, "UniformSamples", D("UniformSamples", "Samples on the uniform grid lo + i (hi - lo)/(n - 1), read back by local cubic "
                             "Lagrange interpolation (fourth order; n >= 4)."))
      .def(py::init([](const py::object& values, double lo, double hi) {
             return UniformSamples(real_vector(values, "samples"), lo, hi);
           }),
           py::arg("values"), py::arg("lo"), py::arg("hi"))
      .def("__call__", [](const UniformSamples& s, const py::object& t) { return map1(s, t); }, py::arg("t"))
      .def_property_readonly("values", [](const UniformSamples& s) { return as_array(s.values()); })
      .def_property_readonly("lo", &UniformSamples::lo)
      .def_property_readonly("hi", &UniformSamples::hi)
      .def("__repr__", [](const UniformSamples& s) {
        return "UniformSamples(n=" + std::to_string(s.values().size()) + ", lo=" + py::repr(py::float_(s.lo())).cast<std::string>() +
               ", hi=" + py::repr(py::float_(s.hi())).cast<std::string>() + ")";
      });

  py::class_<Field2>(m, "Field2", D("Field2", "A coefficient on the triangle: constant, f(x, y), or a function of x or y alone."))
      .def(py::init<>())
      .def_static("constant", &Field2::constant, py::arg("value"))
      .def_static("function", [](py::function f, bool vectorized) {
                    if (vectorized) return vectorized2(std::move(f), "Field2.function");
                    return Field2::function(callable2(std::move(f), "Field2.function"));
                  },
                  py::arg("fn"), py::arg("vectorized") = false,
                  "f(x, y): a callable of two floats, or (vectorized=True) of two arrays returning an array, "
                  "called once per set of points")
      .def_static(
          "of_x",
          [](const py::object& f, double lo, double hi, bool vectorized) {
            return one_variable_field(Field2::Kind::of_x, f, lo, hi, vectorized);
          },
          py::arg("fn_or_samples"), py::arg("lo") = 0.0, py::arg("hi") = 1.0, py::arg("vectorized") = false,
          "(x, y) -> fn(x): a callable of one float (of an array with vectorized=True), or samples on the "
          "uniform grid of [lo, hi]")
      .def_static(
          "of_y",
          [](const py::object& f, double lo, double hi, bool vectorized) {
            return one_variable_field(Field2::Kind::of_y, f, lo, hi, vectorized);
          },
          py::arg("fn_or_samples"), py::arg("lo") = 0.0, py::arg("hi") = 1.0, py::arg("vectorized") = false,
          "(x, y) -> fn(y): a callable of one float (of an array with vectorized=True), or samples on the "
          "uniform grid of [lo, hi]")
      .def_property_readonly("kind", [](const Field2& f) { return to_string(f.kind()); })
      .def("__call__", [](const Field2& f, const py::object& x, const py::object& y) { return map2(f, x, y); },
           py::arg("x"), py::arg("y"))
      .def("__repr__", [](const Field2& f) {
        return f.is_constant() ? "Field2.constant(" + py::repr(py::float_(f.constant_value())).cast<std::string>() + ")"
                               : "Field2(" + to_string(f.kind()) + ")";
      });

  py::class_<Field1>(m, "Field1", D("Field1", "Data on a line: alpha + beta x, f(x), or samples."))
      .def(py::init<>())
      .def_static("affine", &Field1::affine, py::arg("alpha"), py::arg("beta"))
      .def_static("constant", &Field1::constant, py::arg("alpha"))
      .def_static("function", [](py::function f, bool vectorized) {
                    if (vectorized) {
                      auto b = vectorized1_batch(std::move(f), "Field1.function");
                      return Field1::function(pointwise(b), b);
                    }
                    return Field1::function(callable1(std::move(f), "Field1.function"));
                  },
                  py::arg("fn"), py::arg("vectorized") = false,
                  "f(x): a callable of one float, or (vectorized=True) of an array returning an array")
      .def_static(
          "samples",
          [](const py::object& v, double lo, double hi) {
            return Field1::samples(UniformSamples(real_vector(v, "Field1.samples"), lo, hi));
          },
          py::arg("values"), py::arg("lo") = 0.0, py::arg("hi") = 1.0)
      .def_property_readonly("is_affine", &Field1::is_affine)
      .def_property_readonly("alpha", &Field1::alpha)
      .def_property_readonly("beta", &Field1::beta)
      .def("__call__", [](const Field1& f, const py::object& x) { return map1(f, x); }, py::arg("x"))
      .def("__repr__", [](const Field1& f) {
        return f.is_affine() ? "Field1.affine(" + py::repr(py::float_(f.alpha())).cast<std::string>() + ", " +
                                   py::repr(py::float_(f.beta())).cast<std::string>() + ")"
                             : std::string("Field1(function)");
      });
}

// The Goursat problem and the summary of its solve.
void bind_problem(py::module_& m) {
  py::class_<GoursatProblem> gp(m, "GoursatProblem", D("GoursatProblem", "K_xx - K_yy = lam(x,y) K + f(x,y) on 0 <= y <= x <= L, K(x,x) = h(x), "
                                "K_y(x,0) = g(x) (neumann) or K(x,0) = g(x) (dirichlet)"));
  gp.def(py::init([](double L, const std::string& edge, const py::object& lam, const py::object& f,
                     const py::object& h, const py::object& g) {
           GoursatProblem p;
           p.L = L;
           p.edge = parse_enum<EdgeCondition>(edge, "edge");
           p.lambda = field2_from(lam, "lam");
           p.f = field2_from(f, "f");
           p.h = field1_from(h, "h");
           p.g = field1_from(g, "g");
           p.validate("GoursatProblem");
           return p;
         }),
         py::arg("L") = GoursatProblem{}.L, py::arg("edge") = to_string(GoursatProblem{}.edge),
         py::arg("lam") = 0.0, py::arg("f") = 0.0, py::arg("h") = 0.0, py::arg("g") = 0.0)
      .def_readwrite("L", &GoursatProblem::L)
      .def_readwrite("lam", &GoursatProblem::lambda)
      .def_readwrite("f", &GoursatProblem::f)
      .def_readwrite("h", &GoursatProblem::h)
      .def_readwrite("g", &GoursatProblem::g);
  enum_field(gp, "edge", &GoursatProblem::edge, "edge");
  add_repr(gp, "GoursatProblem", {"L", "edge", "lam", "f", "h", "g"});
  def(m, "has_closed_form", &has_closed_form, py::arg("problem"));

  bind_result<GoursatSummary>(m, "GoursatSummary", D("GoursatSummary"));
}

// The solution, the solver and the closed forms.
void bind_solution(py::module_& m) {
  py::class_<GoursatSolution>(m, "GoursatSolution", D("GoursatSolution", "The computed kernel: sol(x, y), sol.evaluate(x, y), sol.grid()"))
      .def_property_readonly("ok", &GoursatSolution::ok)
      .def_property_readonly("status", [](const GoursatSolution& s) { return to_string(s.summary().status); })
      .def_property_readonly("message", [](const GoursatSolution& s) { return s.summary().message; })
      .def_property_readonly("summary", &GoursatSolution::summary)
      .def_property_readonly("L", &GoursatSolution::L)
      .def(
          "__call__",
          [](const GoursatSolution& s, const py::object& x, const py::object& y) {
            if (!s.ok()) throw std::invalid_argument("the solve failed (" + to_string(s.summary().status) + "): " + s.summary().message);
            return map2([&s](double a, double b) { return s(a, b); }, x, y);
          },
          py::arg("x"), py::arg("y"), "K at (x, y) in the triangle (numbers or arrays)")
      .def(
          "evaluate",
          [](const GoursatSolution& s, double x, double y) {
            const KernelValue v = s.evaluate(x, y);
            return py::make_tuple(v.K, v.Kx, v.Ky);
          },
          py::arg("x"), py::arg("y"), "(K, K_x, K_y) at (x, y)")
      .def(
          "grid",
          [](const GoursatSolution& s) {
            const auto g = s.grid();
            return py::make_tuple(as_array(g, &GridPoint::x), as_array(g, &GridPoint::y), as_array(g, &GridPoint::K));
          },
          "(x, y, K): the nodes the method computed and its values there")
      .def("__repr__", [](const GoursatSolution& s) {
        return "GoursatSolution(" + std::string(py::repr(py::cast(s.summary()))) + ")";
      });

  def(m, 
      "solve_goursat",
      [](const GoursatProblem& p, const py::kwargs& kw) {
        const GoursatOptions o = options_from(kw, goursat_option_fields(), GoursatOptions{}, "solve_goursat");
        py::gil_scoped_release release;
        return solve_goursat(p, o);
      },
      py::arg("problem"),
      ("solve_goursat(problem, " + defaults_of(goursat_option_fields()) + ")\nOptions: GoursatOptions (goursat.hpp).")
          .c_str());
  def(m, "bessel_series", &bessel_series, py::arg("m"), py::arg("w"));
  def(m, "closed_form", [](const GoursatProblem& p, double x, double y) {
    const KernelValue v = closed_form(p, x, y);
    return py::make_tuple(v.K, v.Kx, v.Ky);
  }, py::arg("problem"), py::arg("x"), py::arg("y"), "(K, K_x, K_y) of a problem with a closed form");
}

}  // namespace

void init_goursat(py::module_& m) {
  bind_fields(m);
  bind_problem(m);
  bind_solution(m);
}

}  // namespace hyperarm::python
