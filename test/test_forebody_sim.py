"""
forebody_sim alone: lockstep, timeouts, exact free fall and constant force, parameters.

The node runs in-process under a namespace of its own; the test plays the inflation node
(subscribes the twist, answers with riser forces when it chooses) over real DDS.
"""

import math
from pathlib import Path
import signal
import subprocess
import sys
import time

from conftest import random_topic, spin_until
import pytest
import yaml

G = 9.80665
START_NS = 1_000_000_000


class Responder:
    """Plays inflation_node: records the twists, answers with a force function or not."""

    def __init__(self, executor, context, namespace, force=None):
        """Subscribe ``<ns>/forebody/twist``; publish ``<ns>/forebody/riser_force``."""
        from geometry_msgs.msg import TwistStamped, WrenchStamped
        from purvis_ros.nodes.forebody_sim import QOS
        import rclpy
        from rclpy.qos import qos_profile_sensor_data

        self.node = rclpy.create_node('responder', namespace=namespace, context=context)
        executor.add_node(self.node)
        self.twists = []
        self.force = force        # None: do not answer; else f(stamp_ns, velocity) -> force
        self.pub = self.node.create_publisher(WrenchStamped, 'forebody/riser_force', QOS)
        self.node.create_subscription(TwistStamped, 'forebody/twist', self._on_twist,
                                      qos_profile_sensor_data)
        self._msg_type = WrenchStamped

    def _on_twist(self, msg):
        ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        v = msg.twist.linear
        self.twists.append((ns, (v.x, v.y, v.z), msg.header.frame_id))
        if self.force is not None:
            self.answer(ns, self.force(ns, (v.x, v.y, v.z)))

    def answer(self, ns, force):
        """Publish a riser force for stamp ``ns`` [ns]."""
        m = self._msg_type()
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        m.header.frame_id = 'map'
        m.wrench.force.x, m.wrench.force.y, m.wrench.force.z = force
        self.pub.publish(m)


def make_sim(executor, context, namespace, **params):
    """Create a ForebodySim in ``namespace`` with parameter overrides; add it to executor."""
    from purvis_ros.nodes.forebody_sim import ForebodySim
    from rclpy.parameter import Parameter

    defaults = {'startup_delay': 0.0, 'rate': 100.0, 'duration': 0.5}
    defaults.update(params)
    overrides = [Parameter(k, value=v) for k, v in defaults.items()]
    sim = ForebodySim(argv=[], context=context, namespace=namespace,
                      parameter_overrides=overrides)
    executor.add_node(sim)
    return sim


def spin_for(executor, seconds):
    """Spin ``executor`` for ``seconds`` of wall time."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.01)


@pytest.fixture
def namespace():
    """Return a namespace no other test uses."""
    return '/' + random_topic('fs')


def test_publishes_next_state_only_after_the_force_for_this_one(
        ros_context, ros_executor, namespace):
    resp = Responder(ros_executor, ros_context, namespace)
    sim = make_sim(ros_executor, ros_context, namespace, response_timeout=60.0)
    assert spin_until(ros_executor, lambda: len(resp.twists) == 1, 10.0)
    assert resp.twists[0][0] == START_NS
    assert resp.twists[0][1] == pytest.approx((0.0, 0.0, -50.0), abs=1e-12)
    assert resp.twists[0][2] == 'map'
    spin_for(ros_executor, 0.3)
    assert len(resp.twists) == 1, 'state 1 published without the force for state 0'
    resp.answer(START_NS + 10_000_000, (0.0, 0.0, 0.0))   # the stamp of state 1: too early
    resp.answer(START_NS - 1, (0.0, 0.0, 0.0))
    assert spin_until(ros_executor, lambda: sim.unexpected == 2, 5.0)
    spin_for(ros_executor, 0.2)
    assert len(resp.twists) == 1
    resp.answer(START_NS, (0.0, 0.0, 0.0))
    assert spin_until(ros_executor, lambda: len(resp.twists) == 2, 5.0)
    assert resp.twists[1][0] == START_NS + 10_000_000
    spin_for(ros_executor, 0.3)
    assert len(resp.twists) == 2
    assert sim.timeouts == 0


def test_timeout_is_counted_reported_and_retried(ros_context, ros_executor, namespace):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

    resp = Responder(ros_executor, ros_context, namespace)
    reports = []
    resp.node.create_subscription(DiagnosticArray, '/diagnostics', lambda m: reports.extend(
        s for s in m.status if s.hardware_id == namespace + '/forebody_sim'), 10)
    sim = make_sim(ros_executor, ros_context, namespace, response_timeout=0.2,
                   diagnostics_period=0.1)
    assert spin_until(ros_executor, lambda: len(resp.twists) >= 3, 10.0)
    assert {ns for ns, _, _ in resp.twists} == {START_NS}, 'retries repeat state 0'
    assert sim.timeouts >= 2 and sim.retries == sim.timeouts
    assert spin_until(ros_executor, lambda: any(
        s.level == DiagnosticStatus.WARN and 'timeouts' in s.message for s in reports), 5.0)
    values = {kv.key: kv.value for kv in reports[-1].values}
    assert int(values['timeouts']) >= 1 and values['state'] == '0'
    resp.force = lambda ns, v: (0.0, 0.0, 0.0)            # the node comes back
    resp.answer(START_NS, (0.0, 0.0, 0.0))
    assert spin_until(ros_executor, lambda: sim.phase == 'done', 10.0)
    assert [ns for ns, _, _ in resp.twists][-51:] == [START_NS + k * 10_000_000
                                                      for k in range(51)]


def test_zero_force_on_timeout_steps_on_in_free_fall(ros_context, ros_executor, namespace):
    resp = Responder(ros_executor, ros_context, namespace)
    sim = make_sim(ros_executor, ros_context, namespace, response_timeout=0.05,
                   on_timeout='zero_force', duration=0.03)
    assert spin_until(ros_executor, lambda: sim.phase == 'done', 10.0)
    assert sim.timeouts == 4 and sim.retries == 0             # states 0..3 unanswered
    assert [ns for ns, _, _ in resp.twists] == [START_NS + k * 10_000_000 for k in range(4)]
    assert resp.twists[-1][1][2] == pytest.approx(-50.0 - G * 0.03, abs=1e-12)


@pytest.mark.parametrize('hold', ['linear', 'zoh'])
def test_free_fall_with_zero_force_is_exact(ros_context, ros_executor, namespace, hold):
    resp = Responder(ros_executor, ros_context, namespace, force=lambda ns, v: (0.0, 0.0, 0.0))
    sim = make_sim(ros_executor, ros_context, namespace, rate=200.0, duration=0.5,
                   force_hold=hold, initial_altitude=500.0)
    assert spin_until(ros_executor, lambda: sim.phase == 'done', 20.0)
    assert len(resp.twists) == 101
    for k, (ns, v, _) in enumerate(resp.twists):
        t = k * 0.005
        assert ns == START_NS + k * 5_000_000
        assert v == pytest.approx((0.0, 0.0, -50.0 - G * t), abs=1e-9)
    t = 0.5
    assert sim.body.position[2] == pytest.approx(500.0 - 50.0 * t - 0.5 * G * t * t, abs=1e-9)
    assert sim.end_reason.startswith('duration')


@pytest.mark.parametrize('hold', ['linear', 'zoh'])
def test_constant_force_is_integrated_exactly(ros_context, ros_executor, namespace, hold):
    mass, lift = 100.0, 1.5 * 100.0 * G                    # net 0.5 g upward
    resp = Responder(ros_executor, ros_context, namespace,
                     force=lambda ns, v: (30.0, -40.0, lift))
    sim = make_sim(ros_executor, ros_context, namespace, rate=100.0, duration=0.3,
                   force_hold=hold, heading=math.pi / 2,
                   **{'forebody.gravity_angle': math.pi / 2, 'forebody.initial_speed': 20.0})
    assert spin_until(ros_executor, lambda: sim.phase == 'done', 20.0)
    assert len(resp.twists) == 31
    assert resp.twists[0][1] == pytest.approx((0.0, 20.0, 0.0), abs=1e-12)
    a = (30.0 / mass, -40.0 / mass, lift / mass - G)
    for k, (_, v, _) in enumerate(resp.twists):
        t = k * 0.01
        expect = (a[0] * t, 20.0 + a[1] * t, a[2] * t)
        assert v == pytest.approx(expect, abs=1e-9)
    t = 0.3
    assert sim.body.position == pytest.approx(
        [0.5 * a[0] * t * t, 20.0 * t + 0.5 * a[1] * t * t, 1000.0 + 0.5 * a[2] * t * t],
        abs=1e-9)


def test_ground_contact_ends_the_run(ros_context, ros_executor, namespace):
    resp = Responder(ros_executor, ros_context, namespace, force=lambda ns, v: (0.0, 0.0, 0.0))
    sim = make_sim(ros_executor, ros_context, namespace, initial_altitude=1.0, duration=10.0,
                   **{'forebody.initial_speed': 10.0})
    assert spin_until(ros_executor, lambda: sim.phase == 'done', 20.0)
    # z(t) = 1 - 10 t - g t^2 / 2 < 0 first at t = 0.1 s (k = 10): states 0..9 published
    assert len(resp.twists) == 10
    assert sim.end_reason.startswith('ground contact')


def test_linear_hold_is_exact_for_a_ramp_after_the_first_step():
    from purvis_ros.nodes.forebody_sim import PointMass

    c, m, dt = 1000.0, 10.0, 0.01                        # F = c t along +x, no gravity
    for hold, exact_after in (('linear', True), ('zoh', False)):
        body = PointMass(m, 0.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], hold)
        for k in range(50):
            body.step(dt, [c * k * dt, 0.0, 0.0])
        t = 50 * dt
        # the first step holds F_0 = 0: both lose c dt^2 / (2 m) there
        exact = c * t * t / (2 * m)
        first_step_loss = c * dt * dt / (2 * m)
        if exact_after:
            assert body.velocity[0] == pytest.approx(exact - first_step_loss, abs=1e-9)
        else:                                             # zoh lags half a step throughout
            assert body.velocity[0] == pytest.approx(exact - c * t * dt / (2 * m), abs=1e-9)


def test_forebody_keys_come_from_the_inflation_node_section(tmp_path):
    from purvis_ros import config
    from purvis_ros.nodes.sim_params import params_files, shared_defaults

    doc = yaml.safe_load(Path(config.__file__).parent.parent.joinpath(
        'config', 'full_scale_solid.yaml').read_text())
    doc['inflation_node']['ros__parameters']['forebody']['mass'] = 42.0
    doc['forebody_sim'] = {'ros__parameters': {'rate': 250.0, 'initial_altitude': 300.0}}
    path = tmp_path / 'both.yaml'
    path.write_text(yaml.safe_dump(doc))
    argv = ['forebody_sim', '--ros-args', '--params-file', str(path), '-p', 'x:=1']
    assert params_files(argv) == [str(path)]
    assert params_files(['forebody_sim', '--params-file', 'not_ros_args.yaml']) == []
    values, sources = shared_defaults(argv)
    assert values['forebody.mass'] == 42.0 and values['forebody.initial_speed'] == 50.0
    assert sources == [str(path)]
    params, flat = config.load(path)        # the shared reader ignores forebody_sim's section
    assert params.forebody_mass == 42.0 and 'rate' not in flat


def test_a_deployment_config_starts_the_forebody_at_the_stages_speed(tmp_path):
    """The stage's line-stretch speed, not the shipped config's 50 m/s (docs/model.md 17)."""
    from purvis_ros import config
    from purvis_ros.nodes.sim_params import shared_defaults

    doc = yaml.safe_load(Path(config.__file__).parent.parent.joinpath(
        'config', 'full_scale_solid.yaml').read_text())
    section = doc['inflation_node']['ros__parameters']
    del section['forebody']['initial_speed'], section['canopy']['initial_speed_ratio']
    section['deployment'] = {'release_speed': 50.0, 'bag_mass': 0.5, 'drag_area': 0.5,
                             'forebody_drag_area': 0.64, 'canopy_release': 'progressive'}
    path = tmp_path / 'deploy.yaml'
    path.write_text(yaml.safe_dump(doc))
    values, sources = shared_defaults(['forebody_sim', '--ros-args', '--params-file',
                                       str(path)])
    params, _ = config.load(path)
    assert values['forebody.initial_speed'] == params.forebody_speed
    assert 48.0 < params.forebody_speed < 49.5 and sources == [str(path)]   # 48.94 m/s


def test_an_incomplete_deployment_block_is_an_error_naming_the_key(tmp_path):
    """No silent fallback to the shipped 50 m/s: the missing key and the file are named."""
    from purvis_ros import config
    from purvis_ros.nodes.sim_params import shared_defaults

    doc = yaml.safe_load(Path(config.__file__).parent.parent.joinpath(
        'config', 'full_scale_solid.yaml').read_text())
    section = doc['inflation_node']['ros__parameters']
    del section['forebody']['initial_speed'], section['canopy']['initial_speed_ratio']
    section['deployment'] = {'release_speed': 50.0, 'drag_area': 0.5,
                             'forebody_drag_area': 0.64, 'canopy_release': 'progressive'}
    path = tmp_path / 'deploy.yaml'
    path.write_text(yaml.safe_dump(doc))
    argv = ['forebody_sim', '--ros-args', '--params-file', str(path)]
    with pytest.raises(ValueError, match='deployment.bag_mass') as info:
        shared_defaults(argv)
    assert str(path) in str(info.value)
    more = tmp_path / 'bag.yaml'                  # the key in a later file completes it
    more.write_text(yaml.safe_dump(
        {'inflation_node': {'ros__parameters': {'deployment': {'bag_mass': 0.5}}}}))
    values, sources = shared_defaults(argv + ['--params-file', str(more)])
    assert 48.0 < values['forebody.initial_speed'] < 49.5
    assert sources == [str(path), str(more)]


def test_params_file_sections_reach_the_console_script(tmp_path):
    """Both sections apply; SIGINT ends it with status 0; a bad value exits 2, no traceback."""
    exe = Path(sys.executable).parent / 'forebody_sim'
    path = tmp_path / 'p.yaml'
    doc = {'inflation_node': {'ros__parameters': {'forebody': {'mass': 42.0}}},
           'forebody_sim': {'ros__parameters': {'rate': 250.0}}}
    path.write_text(yaml.safe_dump(doc))
    proc = subprocess.Popen([str(exe), '--ros-args', '--params-file', str(path)],
                            stderr=subprocess.PIPE, text=True)
    line = ''
    while 'ready:' not in line:
        line = proc.stderr.readline()
        assert line, 'forebody_sim ended before it was ready'
    assert '42 kg at 50 m/s' in line and 'dt 0.004 s' in line
    proc.send_signal(signal.SIGINT)
    rest = proc.communicate(timeout=60)[1]     # a liveness bound: the machine is shared
    assert proc.returncode == 0 and 'Traceback' not in rest

    doc['forebody_sim']['ros__parameters']['rate'] = -5.0
    path.write_text(yaml.safe_dump(doc))
    done = subprocess.run([str(exe), '--ros-args', '--params-file', str(path)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert 'Parameter rate out of range' in done.stderr and 'value: -5.0' in done.stderr
    assert 'Traceback' not in done.stderr


def test_an_infinite_mass_is_held_at_its_velocity():
    """A wind tunnel's forebody: gravity and the riser force move it not at all."""
    from purvis_ros.nodes.forebody_sim import PointMass

    body = PointMass(math.inf, 9.80665, [0.0, 0.0, 100.0], [3.0, 0.0, -15.0])
    for _ in range(100):
        body.step(0.01, [0.0, 1e6, 1e6])
    assert body.velocity == [3.0, 0.0, -15.0]
    assert body.position == pytest.approx([3.0, 0.0, 85.0], abs=1e-12)
