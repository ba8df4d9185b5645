"""Issue 14's scenario wiring on the explicit registry: the ``[observer]`` section and the
``k = "auto"`` design in ``summary.json``."""

import importlib
import math

import pytest

from mjship.controllers.observer import ObservedController


def test_observer_is_declared_in_the_registry_without_import_side_effects():
    from mjship.scenario import observer, registry

    before = (dict(registry.EXTRA_SECTIONS), dict(registry.EXTRA_FIELDS), dict(registry.CONTROLLER_WRAPPERS))
    importlib.reload(observer)  # importing the section's module changes no registry
    assert (
        registry.EXTRA_SECTIONS["observer"].__module__,
        registry.EXTRA_FIELDS["observer"] is not None,
        registry.CONTROLLER_WRAPPERS["observer"].__module__,
    ) == ("mjship.scenario.observer", True, "mjship.scenario.observer")
    assert [set(d) for d in before] == [
        set(registry.EXTRA_SECTIONS),
        set(registry.EXTRA_FIELDS),
        set(registry.CONTROLLER_WRAPPERS),
    ]


@pytest.mark.slow  # among the default suite's slowest (~10-25 s on 2 cores); CI runs it
def test_observer_section_resolved_with_its_defaults():
    from mjship.scenario.scenario import load_scenario, resolve_scenario

    sc = load_scenario(resolve_scenario("container-ilos-route-rough-sea"))
    resolved = sc.resolved()["observer"]
    assert resolved["type"] == "wave_filter"
    from mjship.scenario import observer

    assert resolved["zeta"] == 0.3  # the file's (a wider notch for the encounter frequency)
    assert observer.FIELDS["zeta"].default == 0.1
    assert resolved["wave_ratio"] == 1.0 and resolved["frequency"] == "encounter"  # the FIELDS defaults, filled in
    setup = sc.build()
    assert isinstance(setup.controller, ObservedController)
    # no peak_period in the file: the filter is tuned to the peak period of its waves (WMO "rough")
    from mjship.environment.seastate import sea_state

    assert "peak_period" not in sc.data["observer"]
    assert setup.controller.observer.w0 == pytest.approx(2 * math.pi / sea_state("rough").tp)


def test_auto_design_in_the_run_summary():
    """``summary.json`` of a ``k = "auto"`` route run holds the design that
    :func:`mjship.controllers.tytus_design.design_chain` gives for the container ship's linearisation."""
    from mjship.controllers.tytus_design import design_chain
    from mjship.scenario.scenario import load_scenario, resolve_scenario
    from mjship.vessels.container.control_design import linear_design_model

    sc = load_scenario(resolve_scenario("paper-a-los-route")).with_changes("controller", k="auto")
    sc = sc.with_changes("scenario", duration=5.0)
    log, setup = sc.run()
    summary = sc.summary(log, setup)
    dyn = setup.plant.dynamics
    A, b, u0 = linear_design_model(dyn, n_rpm=setup.plant.shaft_rpm)
    st = dyn.steering
    expected = design_chain(
        A,
        b,
        delta_max=st.delta_max,
        rate_max=st.rate_max,
        time_constant=st.time_constant if st.time_constant > 0 else 0.1,
        period=sc.settings["control_period"],
        bandwidth=u0 / sc.data["controller"]["distance"],
        amplitude=math.radians(10.0),
        rudder_sign=-1.0 if dyn.yaw_sign is None else dyn.yaw_sign,
    )
    assert summary["tytus_design"]["k"] == pytest.approx(expected.k)
    assert summary["tytus_design"]["lam"] == pytest.approx(expected.lam)
    assert setup.controller.autopilot.k == pytest.approx(expected.k)


@pytest.mark.parametrize(
    "table, key",
    [
        ({"type": "wave_filter", "wave_motion": 0.001}, "wave_motion"),  # a model observer's key
        ({"type": "wave_filter", "position_noise": 0.002}, "position_noise"),
        ({"type": "model", "channels": ["x", "y"]}, "channels"),  # a wave filter's key
        ({"type": "model", "lf_bandwidth": 0.1}, "lf_bandwidth"),
        ({"frequency": "peak", "wave_direction_deg": 45.0}, "wave_direction_deg"),  # read only at encounter
    ],
)
def test_observer_keys_the_chosen_type_does_not_read_are_refused_by_name(table, key):
    """A key the observer would ignore is one line naming it (exit 2 at the CLI), not silently dropped."""
    from mjship.core.schema import ScenarioError
    from mjship.scenario import observer

    with pytest.raises(ScenarioError, match=rf"^\[observer\]\.{key}: not read (by|with) ") as err:
        observer.check(table)
    assert "\n" not in str(err.value)


def test_observer_errors_are_not_wrapped_twice():
    """A model observer on a vessel without a planar design model: the message names the key once."""
    import copy

    from mjship.core.schema import ScenarioError
    from mjship.scenario.scenario import Scenario, load_scenario, resolve_scenario

    data = copy.deepcopy(load_scenario(resolve_scenario("container-ilos-route-rough-sea")).data)
    data["observer"] = {"type": "model"}
    with pytest.raises(ScenarioError) as err:
        Scenario(data, "x").build()
    assert str(err.value).startswith('[observer].type: "model" needs a planar design model'), str(err.value)


def test_a_rudder_manoeuvre_needs_a_hull_with_a_rudder_servo():
    """The manoeuvre controllers ask the plant's dynamics for its declared rudder servo (no vessel class)."""
    from mjship.core.schema import ScenarioError
    from mjship.scenario.scenario import Scenario, load_scenario

    cybership = load_scenario("eight")
    with pytest.raises(ScenarioError, match="needs a rudder ship"):
        Scenario({**cybership.data, "controller": {"type": "rudder_step"}}, cybership.source).build()
    setup = load_scenario("container-turning-circle").build()
    assert setup.plant.dynamics.steering is not None and type(setup.controller).__name__ == "RudderStep"
