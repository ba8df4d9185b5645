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
