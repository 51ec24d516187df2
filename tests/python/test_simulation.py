"""interphase.Simulation: a free fall and a head-on impact against their analytic solutions,
the command line's run to the bit, particle arrays in id order across rebuilds and reorders of
a store with shuffled ids, setters by id, walls moved from Python, callback counts, Ctrl-C
between steps, bad input, and a run of 10^5 steps that does not grow the process."""

import math
import os
import signal
import threading

import numpy as np
import pytest

import interphase

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SETTLING = os.path.join(SOURCE, "tools", "scenes", "settling.toml")

SAND = """
[[materials]]
name = "sand"
density = 2650.0
shear_modulus = 29.0e9
poisson = 0.3
"""


FRICTIONLESS = '[[friction]]\npair = ["sand", "sand"]\nsliding = 0.0\n'
FRICTION = '[[friction]]\npair = ["sand", "sand"]\nsliding = 0.5\n'


def particle(pid, x, y, radius, vx=0.0, vy=0.0):
    return (f"[[particles]]\nid = {pid}\nx = {x!r}\ny = {y!r}\nradius = {radius!r}\nvx = {vx!r}\nvy = {vy!r}\n"
            "material = \"sand\"\n")


def test_a_free_fall_follows_the_parabola():
    scene = ("[model]\ngravity = [0.0, -9.81]\n" + SAND + particle(7, 0.0, 1.0, 0.001, vx=0.1, vy=2.0) +
             "[time]\ndt = 1e-4\nsteps = 1000\n")
    sim = interphase.Simulation.from_string(scene)
    assert sim.dt == 1e-4 and sim.scene_steps == 1000 and list(sim.ids) == [7]
    seen = []

    def check(s):
        t = s.time
        assert s.positions[0] == pytest.approx([0.1 * t, 1.0 + 2.0 * t - 0.5 * 9.81 * t * t], rel=0, abs=1e-13)
        assert s.velocities[0] == pytest.approx([0.1, 2.0 - 9.81 * t], rel=0, abs=1e-12)
        seen.append(s.steps_done)

    assert sim.run(every=50, callback=check) == 1000
    assert seen == list(range(50, 1001, 50))
    assert sim.time == pytest.approx(0.1, rel=1e-12)


def test_a_head_on_impact_lasts_as_long_as_hertz_says():
    radius, v0, g, nu, rho = 1e-3, 1.0, 29.0e9, 0.3, 2650.0
    scene = (SAND + FRICTIONLESS + particle(1, -radius - 1e-5, 0.0, radius, vx=v0) + particle(2, radius + 1e-5, 0.0, radius, vx=-v0) +
             "[time]\ndt = 2e-9\nsteps = 12000\n")
    sim = interphase.Simulation.from_string(scene)
    assert "frictionless" in sim.model  # Hertz alone
    touching = []

    def watch(s):
        p = s.positions
        touching.append(np.hypot(*(p[1] - p[0])) < 2 * radius)
        n = len(s.contacts()["i"])
        assert n == touching[-1]  # the contact list agrees with the geometry

    sim.run(every=1, callback=watch)
    assert touching[0] is np.False_ and touching[-1] is np.False_
    duration = sum(touching) * sim.dt
    # Hertz: F = 4/3 E* sqrt(R*) d^1.5; d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) and
    # t_c = 2 d_max / v * integral_0^1 dx / sqrt(1 - x^(5/2)) = (4/5) B(2/5, 1/2) d_max / v.
    e_star = 2 * g * (1 + nu) / (2 * (1 - nu * nu))
    m_star = 0.5 * 4 / 3 * math.pi * radius ** 3 * rho
    r_star, v = radius / 2, 2 * v0
    d_max = (15 * m_star * v * v / (16 * e_star * math.sqrt(r_star))) ** 0.4
    beta = math.gamma(0.4) * math.gamma(0.5) / math.gamma(0.9)
    expected = 0.8 * beta * d_max / v
    assert duration == pytest.approx(expected, rel=2e-3)
    # Undamped: the grains leave at the speed they came.
    assert sim.velocities[:, 0] == pytest.approx([-v0, v0], rel=1e-6)


def test_stepping_from_python_gives_the_command_line_run_to_the_bit(tmp_path):
    overrides = {"time.duration": 0.001, "output.contacts": True}
    interphase.run(SETTLING, tmp_path / "cli", overrides=overrides, threads=1)
    sim = interphase.Simulation.from_file(SETTLING, overrides=overrides, threads=1)
    sim.run(every=333, callback=lambda s: s.positions)  # reading the state changes nothing
    final = interphase.read_snapshot(tmp_path / "cli" / "snapshots" / "final.csv")
    order = np.argsort(final["id"])
    assert np.array_equal(sim.ids, final["id"][order])
    snap = sim.snapshot()
    for column in ("x", "y", "rotation", "vx", "vy", "omega", "fx", "fy", "torque", "mass"):
        assert np.array_equal(snap[column], final[column][order]), column
    # Still falling: no contact yet, in the file as in the simulation.
    assert len(interphase.read_contacts(tmp_path / "cli" / "snapshots" / "final-contacts.csv")["i"]) == 0
    assert len(sim.contacts()["i"]) == 0
    with pytest.raises(interphase.InputError, match="final.csv"):
        interphase.read_contacts(tmp_path / "cli" / "snapshots" / "final.csv")


def shuffled_pile(seed, n=240):
    rng = np.random.default_rng(seed)
    ids = rng.permutation(np.arange(1000, 1000 + 7 * n, 7))  # unique, in no order
    radii = rng.uniform(0.8e-3, 1.2e-3, n)                    # unique: each one tells its particle
    text = "[model]\ngravity = [0.0, -9.81]\ndamping_normal = 0.3\n" + SAND + FRICTION
    for k in range(n):
        x, y = 2.6e-3 * (k % 20) + 1.5e-3, 2.6e-3 * (k // 20) + 1.5e-3
        text += particle(int(ids[k]), x, y, float(radii[k]), vx=float(rng.uniform(-0.2, 0.2)))
    text += ("[[walls]]\nname = \"box\"\nmaterial = \"sand\"\n"
             "points = [[0.0, 0.1], [0.0, 0.0], [0.0535, 0.0], [0.0535, 0.1]]\n"
             "[time]\ndt = 5e-7\nsteps = 20000\n[neighbours]\nskin = 2e-5\nreorder_every = 1\n")
    return text, dict(zip(ids.tolist(), radii.tolist()))


def test_arrays_stay_in_id_order_across_rebuilds_and_reorders():
    text, radius_of = shuffled_pile(3)
    sim = interphase.Simulation.from_string(text)
    ids = sim.ids
    assert np.array_equal(ids, np.sort(list(radius_of)))
    expected_radius = np.array([radius_of[i] for i in ids])
    last = sim.positions

    def check(s):
        nonlocal last
        assert np.array_equal(s.ids, ids)
        assert np.array_equal(s.radius, expected_radius)
        now = s.positions
        # Each row moves a little between looks, as its grain does; a row that changed grains
        # would jump by a grain spacing (2.6 mm).
        assert np.abs(now - last).max() < 0.3e-3
        last = now
        snap = s.snapshot()
        assert np.array_equal(snap["id"], ids) and np.array_equal(snap["x"], now[:, 0])

    sim.run(every=250, callback=check)
    assert sim.reorders > 20 and sim.neighbour_rebuilds > 20


def test_setters_act_on_the_particles_they_name():
    text, _ = shuffled_pile(5, n=40)
    sim = interphase.Simulation.from_string(text)
    sim.step(10)
    ids = sim.ids
    chosen = ids[[3, 17, 29]]
    v = np.array([[0.1, 0.2], [-0.3, 0.4], [0.5, -0.6]])
    before = sim.velocities
    sim.set_velocities(chosen, v)
    after = sim.velocities
    assert np.array_equal(after[[3, 17, 29]], v)
    others = np.setdiff1d(np.arange(len(ids)), [3, 17, 29])
    assert np.array_equal(after[others], before[others])
    moved = sim.positions
    moved[5] += [1e-4, -2e-4]
    sim.positions = moved
    assert np.array_equal(sim.positions, moved)
    with pytest.raises(RuntimeError, match="step first"):
        sim.contacts()  # the forces belong to the lists before the move
    sim.step(1)
    assert len(sim.contacts()["i"]) >= 0
    with pytest.raises(interphase.InputError, match="no particle has id 2"):
        sim.set_velocities([2], [[0.0, 0.0]])
    with pytest.raises(interphase.InputError, match=r"shape \(2, 2\)"):
        sim.set_velocities(chosen[:2], [0.0, 0.0])
    with pytest.raises(interphase.InputError, match="finite"):
        sim.set_positions(chosen[:1], [[np.nan, 0.0]])
    with pytest.raises(AttributeError):
        sim.radius = np.ones(len(ids))


def test_a_wall_moved_from_python_goes_where_it_is_sent():
    sim = interphase.Simulation.from_file(SETTLING, threads=1)
    floor = sim.walls[0]
    assert floor.name == "floor" and floor.points.shape == (31, 2)
    start = floor.points
    floor.velocity = (0.0, -0.05)
    sim.step(400)
    assert floor.velocity == pytest.approx([0.0, -0.05])
    assert floor.displacement == pytest.approx([0.0, -0.05 * 400 * sim.dt], rel=1e-9)
    assert floor.points - start == pytest.approx(np.tile([0.0, -0.05 * 400 * sim.dt], (31, 1)), rel=1e-6, abs=1e-15)
    with pytest.raises(interphase.InputError):
        floor.velocity = (1.0, float("nan"))


def test_callbacks_come_every_so_many_steps_and_false_stops():
    sim = interphase.Simulation.from_file(SETTLING, threads=1)
    calls = []
    assert sim.run(steps=1000, every=100, callback=lambda s: calls.append(s.steps_done)) == 1000
    assert calls == list(range(100, 1001, 100))
    calls.clear()
    assert sim.run(steps=1000, every=100, callback=lambda s: calls.append(s.steps_done) or len(calls) < 3) == 300
    assert calls == [1100, 1200, 1300] and sim.steps_done == 1300
    assert sim.run(steps=7, callback=lambda s: calls.append(s.steps_done)) == 7  # every defaults to 1
    assert calls[3:] == list(range(1301, 1308))
    with pytest.raises(ZeroDivisionError):
        sim.run(steps=10, every=5, callback=lambda s: 1 / 0)
    assert sim.steps_done == 1312


def test_ctrl_c_stops_a_run_between_steps():
    sim = interphase.Simulation.from_file(SETTLING, threads=1)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run(steps=10 ** 9)
    finally:
        timer.cancel()
    stopped = sim.steps_done
    assert 0 < stopped < 10 ** 9
    sim.step(10)  # the state is whole: it steps on
    assert sim.steps_done == stopped + 10 and np.isfinite(sim.positions).all()


def test_while_one_thread_steps_a_simulation_the_others_are_refused():
    sim = interphase.Simulation.from_file(SETTLING, threads=1)
    worker = threading.Thread(target=lambda: sim.run(steps=40_000))
    worker.start()
    refused = None
    while worker.is_alive() and refused is None:
        try:
            sim.positions
        except RuntimeError as e:
            refused = str(e)
    worker.join()
    assert refused is not None and "stepping" in refused
    assert sim.steps_done == 40_000 and np.isfinite(sim.positions).all()


def test_a_saved_state_continues_bit_for_bit():
    sim = interphase.Simulation.from_file(SETTLING, threads=1)
    sim.step(500)
    state = sim.save_state()
    sim.step(700)
    expected = sim.snapshot()
    sim.restore_state(state)
    assert sim.steps_done == 500
    sim.step(700)
    again = sim.snapshot()
    for column in ("x", "y", "vx", "omega", "rotation", "fx", "torque"):
        assert np.array_equal(again[column], expected[column]), column
    # Another simulation of the same model takes it; one of another model refuses it.
    other = interphase.Simulation.from_file(SETTLING, threads=1)
    other.restore_state(state)
    assert other.steps_done == 500 and np.array_equal(other.ids, sim.ids)
    # One of the same model and materials but another single grain takes it, the grains with it.
    steel = '[[materials]]\nname = "steel"\ndensity = 7850.0\nshear_modulus = 79.0e9\npoisson = 0.3\n'
    rolling = '[[friction]]\npair = ["sand", "sand"]\nsliding = 0.5\nrolling = 0.05\n'
    single = interphase.Simulation.from_string('[model]\nrolling = "epsd"\n' + SAND + steel + rolling +
                                               particle(1, 0.0, 0.0, 1e-3) + "[time]\nsteps = 1\n")
    assert len(single) == 1 and single.model == sim.model
    single.restore_state(state)
    assert len(single) == len(sim) and np.array_equal(single.ids, sim.ids)
    single.step(700)
    assert np.array_equal(single.positions, sim.positions)
    free_fall = interphase.Simulation.from_string(SAND + FRICTIONLESS + particle(1, 0.0, 0.0, 1e-3) + "[time]\nsteps = 1\n")
    with pytest.raises(interphase.InputError, match="restore_state"):
        free_fall.restore_state(state)
    with pytest.raises(interphase.InputError, match="restore_state"):
        sim.restore_state(b"not a state")


def test_bad_scenes_raise_input_error_naming_the_key():
    text = SAND + FRICTION + particle(1, 0.0, 0.0, 1e-3) + "[time]\nsteps = 1\nstesp = 10\n"
    line = text.splitlines().index("stesp = 10") + 1
    with pytest.raises(interphase.InputError, match=rf"<string>:{line}: time\.stesp: unknown key"):
        interphase.Simulation.from_string(text)
    with pytest.raises(interphase.InputError, match=r"time\.saftey: unknown key"):
        interphase.Simulation.from_file(SETTLING, overrides={"time.saftey": 0.1})
    # numpy's numbers are numbers, and a value TOML cannot hold is refused.
    assert interphase.Simulation.from_file(SETTLING, overrides={"neighbours.reorder_every": np.int64(3),
                                                                "time.safety": np.float64(0.1)}).dt > 0
    with pytest.raises(interphase.InputError, match="cannot write"):
        interphase.Simulation.from_file(SETTLING, overrides={"time.safety": object()})
    with pytest.raises(interphase.InputError, match="interface_shear"):
        interphase.Simulation.from_file(os.path.join(SOURCE, "tests", "cli", "tiny-shear.toml"))


def rss_bytes():
    with open("/proc/self/statm", encoding="ascii") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_a_long_run_does_not_grow_the_process():
    text, _ = shuffled_pile(7, n=20)
    sim = interphase.Simulation.from_string(text)
    looks = []

    def look(s):
        looks.append(len(s.contacts()["i"]) + s.positions.shape[0] + len(s.walls) + len(s.snapshot()))

    sim.run(steps=10_000, every=100, callback=look)
    before = rss_bytes()
    sim.run(steps=100_000, every=100, callback=look)
    grown = rss_bytes() - before
    assert sim.steps_done == 110_000 and len(looks) == 1100
    assert grown < 2 << 20, f"the process grew by {grown} bytes over 10^5 steps"
