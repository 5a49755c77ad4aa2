"""Arguments of the wrong type and unknown keywords are named, with what the function takes,
instead of pybind11's list of signatures; value types compare by value."""
import pytest

import hyperarm as ha


def test_a_wrong_type_names_the_argument_and_the_type_it_takes():
    with pytest.raises(TypeError, match=r"design_observer\(\): argument 'plant' must be PlantCoefficients, got int"):
        ha.design_observer(1)
    with pytest.raises(TypeError, match=r"argument 'N' must be int, got str \(arguments: design, "):
        ha.error_system_spectrum(ha.design_observer(ha.PlantCoefficients(), ha.ObserverTarget()), N="a")
    with pytest.raises(TypeError, match=r"simulate\(\): argument 'loop' must be ClosedLoop, got str"):
        ha.simulate("loop")


def test_an_unknown_keyword_lists_the_accepted_ones():
    with pytest.raises(TypeError, match=r"closed_loop_target\(\) got an unknown keyword 'mode' \(it takes spec, modes\)"):
        ha.closed_loop_target(ha.SegmentSpec(), mode=2)
    with pytest.raises(TypeError, match="unknown keyword 'lenght'"):
        ha.PlantCoefficients(lenght=2.0)


def test_a_correct_call_is_untouched_and_value_types_compare_by_value():
    spec = ha.SegmentSpec()
    assert list(ha.closed_loop_target(spec, 4)) == list(ha.closed_loop_target(spec, modes=4))
    assert ha.PlantCoefficients(a=2.0) == ha.PlantCoefficients(a=2.0)
    assert ha.PlantCoefficients(a=2.0) != ha.PlantCoefficients(a=2.5)
    assert ha.design_observer.__doc__  # the docstring survives the wrapper


def test_a_scenario_shows_what_differs_from_the_defaults():
    assert repr(ha.load_config(None, [])) == "Scenario(the defaults)"
    assert repr(ha.load_config(None, ["plant.c=2", "controller.type=paper"])) == \
        "Scenario(controller.type=paper, plant.c=2.0)"
    assert "SegmentSpec" in type(ha.Scenario).__dict__.get("segment", ha.Scenario.segment).__doc__
