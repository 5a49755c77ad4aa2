"""The classes of the structs with field tables (bind_struct.hpp), each derived from its table, and
the C++ documentation derived from the same rows (docs/field_docs.py, Doxygen's input filter)."""
import copy
import glob
import importlib.util
import os
import pickle

import pytest

import hyperarm as ha

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
HEADERS = sorted(glob.glob(os.path.join(ROOT, "lib", "include", "hyperarm", "*.hpp")))

# Every struct with a table that Python has as a class.
TABLED = [name for name in dir(ha) if isinstance(getattr(ha, name), type) and hasattr(getattr(ha, name), "fields")
          and callable(getattr(getattr(ha, name), "fields"))]


def make(cls):
    """A default instance (a tuning needs a parameter to be valid)."""
    if cls is ha.TuningSpec:
        return cls(ha.SegmentSpec(), [ha.Parameter("controller.cbar", -8.0, -1.0, -4.0)])
    return cls()


def field_docs():
    spec = importlib.util.spec_from_file_location("field_docs", os.path.join(ROOT, "docs", "field_docs.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_struct_with_a_table_is_a_class():
    expected = {"PlantCoefficients", "PhysicalParameters", "ObserverTarget", "ControllerSpec", "GoursatOptions",
                "FredholmOptions", "ObserverDesignOptions", "SensorSpec", "SegmentSpec", "SimulationOptions",
                "SpectrumCheck", "SpectrumOptions", "ModalOptions", "OptimizerOptions", "TuningWeights",
                "TuningConstraints", "TuningSpec", "RobustnessOptions", "Taper", "ExportOptions", "ArmOptions",
                "EnvOptions"}
    assert expected <= set(TABLED)


@pytest.mark.parametrize("name", TABLED)
def test_defaults_properties_and_repr_come_from_the_rows(name):
    cls = getattr(ha, name)
    obj = make(cls)
    for row in cls.fields():
        value = getattr(obj, row["name"])
        assert value == row["default"], (name, row["name"])
        doc = getattr(cls, row["name"]).__doc__
        assert doc.startswith(row["help"]), (name, row["name"], doc)
        if row["unit"]:
            assert f"[{row['unit']}]" in doc
        if row["type"] in ("number", "integer"):
            assert row["rule"] in doc
        assert f"{row['name']}=" in repr(obj)
    assert obj == make(cls) and not (obj != make(cls))


def test_a_keyword_sets_its_field_and_a_broken_rule_names_the_attribute():
    g = ha.GoursatOptions(grid=64, method="marching")
    assert (g.grid, g.method) == (64, "marching")
    with pytest.raises(ValueError, match=r"^grid must be in \[2, 32768\], got 1$"):
        ha.GoursatOptions(grid=1)
    with pytest.raises(ValueError, match=r"^grid must be in \[2, 32768\], got 1$"):
        g.grid = 1
    assert g.grid == 64  # a refused value leaves the field as it was
    with pytest.raises(ValueError, match="grid has the wrong type"):
        g.grid = 2.5
    with pytest.raises(TypeError, match="unknown keyword 'gird'"):
        ha.GoursatOptions(gird=64)
    with pytest.raises(ValueError, match="theta must be in \\[0, 1\\], got 2"):
        ha.ObserverTarget(theta=2.0)


def test_optional_rows_are_none_when_absent():
    s = ha.SegmentSpec()
    assert s.tau_max is None
    s.tau_max = 5.0
    assert s.tau_max == 5.0
    s.tau_max = None
    assert s.tau_max is None
    c = ha.TuningConstraints(tau_max=3.0)
    assert c.tau_max == 3.0


def test_parts_are_the_nested_structs_by_reference():
    s = ha.SegmentSpec()
    s.observer_options.fredholm.nodes = 24
    s.observer_options.kernel.method = "marching"
    s.sensors.noise = 0.01
    assert s.observer_options.fredholm.nodes == 24
    assert s.observer_options.kernel.method == "marching"
    assert s.sensors.noise == 0.01
    assert s.true_plant is None
    s.true_plant = ha.PlantCoefficients(c=2.0)
    assert s.true_plant.c == 2.0
    t = ha.TuningSpec(ha.SegmentSpec(N=16), [ha.Parameter("controller.cbar", -8.0, -1.0, -4.0)])
    t.simulation.t_end = 2.5
    t.weights.effort = 0.5
    assert (t.simulation.t_end, t.weights.effort, t.base.N) == (2.5, 0.5, 16)
    with pytest.raises(ValueError, match=r"^t_end must be > 0, got -1$"):
        t.simulation.t_end = -1.0
    assert t.simulation.t_end == 2.5


def test_a_list_of_names_is_a_list():
    r = ha.RobustnessOptions(parameters=["a", "c"])
    assert r.parameters == ["a", "c"]
    with pytest.raises(ValueError):
        ha.RobustnessOptions(parameters=["a", "q"])
    with pytest.raises(ValueError, match="at least one"):
        ha.RobustnessOptions(parameters=[])


@pytest.mark.parametrize("name", ["PlantCoefficients", "ObserverTarget", "ControllerSpec", "GoursatOptions",
                                  "FredholmOptions", "ObserverDesignOptions", "SensorSpec", "ExportOptions",
                                  "TuningWeights", "TuningConstraints", "ModalOptions", "PhysicalParameters"])
def test_pickling_keeps_every_field(name):
    cls = getattr(ha, name)
    obj = cls()
    for row in cls.fields():  # a value other than the default where the rule allows one
        if row["type"] == "integer" and row["name"] != "seed":
            v = getattr(obj, row["name"])
            try:
                setattr(obj, row["name"], v + 1)
            except ValueError:
                pass
    back = pickle.loads(pickle.dumps(obj))
    assert back == obj and copy.deepcopy(obj) == obj


def test_the_doxygen_brief_of_a_row_is_its_help_unit_and_rule():
    fd = field_docs()
    seen = 0
    for header in HEADERS:
        text = open(header, encoding="utf-8").read()
        for name in TABLED:
            if f"struct {name} {{" not in text:
                continue
            briefs = fd.described(text, name)
            for row in getattr(ha, name).fields():
                brief = briefs[row["member"]]
                expected = row["help"] + (f" [{row['unit']}]" if row["unit"] else "")
                if row["type"] in ("number", "integer"):
                    expected += "; " + row["rule"]
                assert brief == expected, (name, row["name"])
                seen += 1
            filtered = fd.filtered(text)
            assert filtered.count("\n") == text.count("\n")  # Doxygen's line numbers are the header's
    assert seen > 100


def test_a_field_added_to_a_struct_is_documented_and_an_undescribed_member_is_refused(tmp_path):
    # A struct as a header declares it: one member described by a row, one part, one member with a
    # comment of its own, and one member nothing describes.
    header = tmp_path / "probe.hpp"
    header.write_text('''struct Probe {
  int grid = 8;
  double gain = 0.5;  ///< a note of the member's own
  Inner inner{};
  /// a hook, documented here
  std::function<void()> hook;
  int forgotten = 0;
  double commented = 1.0;  ///< a comment of its own is no row for a number

  static const FieldTable<Probe>& fields() {
    using S = Probe;
    static const FieldTable<S> table = {
        field("grid", &S::grid, Range::count(2, 64), "", "lattice intervals"),
        field("gain", &S::gain, Range{0.0, 1.0, true, false}, "1/s", "the \\"gain\\""),
    };
    return table;
  }
  static constexpr auto parts() { return std::tuple{part("inner", &Probe::inner, "the inner options")}; }
};
''')
    fd = field_docs()
    text = header.read_text()
    out = fd.filtered(text).split("\n")
    assert out[1] == "  int grid = 8;  ///< lattice intervals; in [2, 64]"
    assert out[2] == '  double gain = 0.5;  ///< the "gain" [1/s]; in (0, 1]; a note of the member\'s own'
    assert out[3] == "  Inner inner{};  ///< the inner options"
    assert out[6] == "  int forgotten = 0;"  # Doxygen then warns, and the site's build fails
    assert fd.undescribed(text) == [("Probe", "forgotten"), ("Probe", "commented")]
    import subprocess
    import sys
    r = subprocess.run([sys.executable, os.path.join(ROOT, "docs", "field_docs.py"), "--check", str(header)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "Probe::forgotten" in r.stdout


def test_every_result_has_its_outcome():
    results = ["SimulationResult", "ControllerRun", "DiscreteController", "GoursatSummary", "ModalCosts",
               "SpectrumResult", "ObserverDesign", "RobustRadius", "Margins", "StabilityMap", "PointMetrics",
               "ExportVariant", "ExportMargins", "LiouvilleMap", "TaperedDesign"]
    for name in results:
        cls = getattr(ha, name)
        for attr in ("status", "message", "ok", "success", "wall_time_s"):
            assert isinstance(getattr(cls, attr), property), (name, attr)
    d = ha.design_observer(ha.PlantCoefficients(), ha.ObserverTarget())
    assert d.ok and d.status == "success" and d.message == "" and d.wall_time_s > 0
    loop = ha.ClosedLoop(ha.SegmentSpec(N=16))
    c = ha.export_controller(loop)
    assert c.ok and c.wall_time_s > 0  # a call that now times itself


# Every result and record Python has as a class described by its members (bind_result.hpp).
DESCRIBED = [name for name in dir(ha) if isinstance(getattr(ha, name), type) and callable(getattr(getattr(ha, name), "members", None))]


def test_every_result_is_described_by_its_members():
    expected = {"SimulationResult", "TimeSample", "ControllerRun", "DiscreteController", "GoursatSummary",
                "FredholmSummary", "FredholmSolution", "ModalCosts", "SpectrumResult", "ObserverDesign",
                "RobustRadius", "WorstPlant", "Margin", "Margins", "StabilityMap", "PointMetrics", "ExportVariant",
                "ExportMargins", "LiouvilleMap", "TaperedDesign", "Evaluation", "TuningResult", "MultistartResult"}
    assert expected <= set(DESCRIBED)


@pytest.mark.parametrize("name", DESCRIBED)
def test_a_results_attributes_and_briefs_come_from_its_members(name):
    cls = getattr(ha, name)
    fd = field_docs()
    briefs = {}
    for header in HEADERS:
        text = open(header, encoding="utf-8").read()
        if f"struct {name} " in text:
            briefs = fd.described(text, name)
    rows = cls.members()
    assert rows, name
    for row in rows:
        doc = getattr(cls, row["name"]).__doc__
        expected = row["help"] + (f" [{row['unit']}]" if row["unit"] else "")
        assert doc.startswith(expected), (name, row["name"], doc)
        if row["name"] not in ("status", "message", "wall_time_s"):  # Outcome's, in status.hpp
            assert briefs[row["name"]] == expected, (name, row["name"])
    empty = cls()
    shown = repr(empty)
    assert shown.startswith(name + "(")
    if "status" in [r["name"] for r in rows]:
        assert [r["name"] for r in rows][:3] == ["status", "message", "wall_time_s"]
        assert empty.status == "not_computed" and not empty.ok


def test_a_result_pickles_and_compares_by_its_members():
    loop = ha.ClosedLoop(ha.SegmentSpec(N=16))
    sim = ha.simulate(loop, t_end=0.2, dt=0.01)
    again = pickle.loads(pickle.dumps(sim))
    assert again == sim and again.series == sim.series and again.final_error == sim.final_error
    assert list(again.t) == [s.t for s in sim.series]  # a column of the series, from TimeSample's members
    assert not (again != sim)
    a = ha.RobustnessAnalysis(ha.SegmentSpec(N=16), N=16)
    m = a.margins()
    assert pickle.loads(pickle.dumps(m)) == m and m.by_parameter["a"] == m.margins[0]
    assert ha.Margins() != m


def test_a_member_added_to_a_result_is_documented_and_an_undescribed_one_is_refused(tmp_path):
    header = tmp_path / "probe.hpp"
    header.write_text('''struct ProbeResult : Outcome {
  double radius = 0;
  std::vector<double> scales;
  Inner kept;  ///< not a member of the description, documented here
  long long forgotten = 0;
  static constexpr auto members() {
    using R = ProbeResult;
    return std::tuple{member("radius", &R::radius, "1/s", "the \\"radius\\""),
                      member("scales", &R::scales, "", "the scale factors")};
  }
};
''')
    fd = field_docs()
    text = header.read_text()
    out = fd.filtered(text).split("\n")
    assert out[1] == '  double radius = 0;  ///< the "radius" [1/s]'
    assert out[2] == "  std::vector<double> scales;  ///< the scale factors"
    assert fd.undescribed(text) == [("ProbeResult", "forgotten")]


def test_the_robustness_study_is_the_command_lines():
    spec = ha.SegmentSpec(N=12)
    st = ha.robustness_study(spec, ha.MapOptions(points=3, span=0.2), N=12)
    assert st.ok and st.refined and st.fine_N == 24
    assert st.reported.radius <= min(st.radius.radius, st.fine.radius)
    assert st.map.grid.shape == (3, 3) and [m.parameter for m in st.margins.margins] == ["a", "b", "c", "d"]
    with pytest.raises(ValueError, match="y must differ from x"):
        ha.MapOptions(x="c", y="c")


def test_the_law_comparison_is_the_command_lines():
    spec = ha.SegmentSpec(N=16)
    laws = ha.compare_laws(spec, t_end=1.0, dt=0.01)
    assert [L.law for L in laws][0] == "output_feedback" and len(laws) >= 4
    one = ha.run_law(spec, "state_feedback", t_end=1.0, dt=0.01)
    same = [L for L in laws if L.law == "state_feedback"][0]
    assert one.simulation.final_error == same.simulation.final_error
    assert one.spectrum.spectral_abscissa == same.spectrum.spectral_abscissa
