"""pytest suite of the strand Python module (registered with CTest: ctest -L python).

Environment (set by CTest): PYTHONPATH names the module's folder, STRAND_RUNNER the runner,
STRAND_SOURCE_DIR the repository, STRAND_FIXTURE_DIR the test plugins of tests/fixtures.
"""
import csv
import json
import os
import signal
import subprocess
import threading
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import strand

SOURCE = Path(os.environ.get("STRAND_SOURCE_DIR", Path(__file__).resolve().parents[2]))
RUNNER = os.environ.get("STRAND_RUNNER", str(SOURCE / "build" / "bin" / "runner"))
FIXTURES = os.environ.get("STRAND_FIXTURE_DIR", str(SOURCE / "build" / "tests" / "fixtures"))


def runner(*args):
    """Runs the runner; returns (exit code, its 'error: ' line without the prefix or '')."""
    proc = subprocess.run([RUNNER, "-q", *args], capture_output=True, text=True)
    errors = [line for line in proc.stderr.splitlines() if line.startswith("error: ")]
    return proc.returncode, errors[-1][len("error: "):] if errors else ""


def runner_rows(tmp_path, *args):
    """diagnostics.csv of a runner run: the header and the rows as floats (parsed exactly)."""
    code, message = runner("--output", str(tmp_path / "runner"), *args)
    assert code == 0, message
    with open(tmp_path / "runner" / "diagnostics.csv") as f:
        table = list(csv.reader(f))
    return table[0], np.array([[float(x) for x in row] for row in table[1:]])


def table(sim):
    """sim.diagnostics (name -> column) as the rows of diagnostics.csv."""
    return np.column_stack(list(sim.diagnostics.values()))


def sets(*assignments):
    """--set arguments (numbers) for the runner and the same overrides as a dict for strand."""
    args = [a for s in assignments for a in ("--set", s)]
    return args, {k: float(v) for k, v in (s.split("=", 1) for s in assignments)}


def test_models_lists_every_plugin_folder(monkeypatch):
    # Found beside the kernel the module loaded, without STRAND_PLUGIN_PATH.
    monkeypatch.delenv("STRAND_PLUGIN_PATH", raising=False)
    folders = {p.name for p in (SOURCE / "plugins").iterdir() if (p / "CMakeLists.txt").exists()}
    assert folders <= set(strand.models())
    assert "curvature2d" in folders


@pytest.mark.parametrize("model, config, assignments", [
    ("curvature2d", None, ["time.t_end=0.01"]),
    ("curvature3d", SOURCE / "share/configs/two_circles.toml", ["time.t_end=0.02", "output.every=0.005"]),
    ("kirchhoff", SOURCE / "share/configs/rod.toml", ["time.t_end=0.05", "output.every=0.01"]),
])
def test_a_run_gives_the_runners_diagnostics_to_the_bit(tmp_path, model, config, assignments):
    args, overrides = sets(*assignments)
    header, rows = runner_rows(tmp_path, "--model", model, *(["--config", str(config)] if config else []), *args)
    sim = strand.Simulation(model, config=config, set=overrides)
    sim.run()
    assert sim.diagnostic_names == header == list(sim.diagnostics)
    assert all(column.shape == (len(rows),) for column in sim.diagnostics.values())
    assert np.array_equal(table(sim), rows)


def test_a_run_continued_by_run_calls_and_a_restart_is_the_uninterrupted_run(tmp_path):
    whole = strand.Simulation("curvature2d", set={"time.t_end": 0.01})
    whole.run()
    parts = strand.Simulation("curvature2d", set={"time.t_end": 0.01})
    parts.run(until=0.003)
    parts.run(until=0.006)
    parts.checkpoint(tmp_path / "saved")
    again = strand.Simulation.restart(tmp_path / "saved")
    assert again.t == parts.t and np.array_equal(again.state, parts.state)
    again.run(until=0.01)
    parts.run(until=0.01)
    assert np.array_equal(parts.state, whole.state)
    assert np.array_equal(again.state, whole.state)
    assert np.array_equal(table(parts)[-1], table(whole)[-1])
    # The runner continues the saved folder to the same end.
    code, message = runner("--restart", str(tmp_path / "saved"), "--set", "time.t_end=0.01")
    assert code == 0, message
    with open(tmp_path / "saved" / "diagnostics.csv") as f:
        last = [float(x) for x in list(csv.reader(f))[-1]]
    assert np.array_equal(last, table(whole)[-1])


def test_a_checkpoint_folder_has_the_run_json_the_runner_writes(tmp_path):
    sim = strand.Simulation("curvature2d", set={"time.t_end": 0.01})
    sim.run(until=0.004)
    sim.checkpoint(tmp_path / "saved")
    code, message = runner("--model", "curvature2d", "--set", "time.t_end=0.004", "--output", str(tmp_path / "cli"))
    assert code == 0, message
    with open(tmp_path / "saved" / "run.json") as f:
        saved = json.load(f)
    with open(tmp_path / "cli" / "run.json") as f:
        cli = json.load(f)
    assert list(saved) == list(cli)
    for key in ("model", "config", "status", "t_reached", "steps", "rhs_evaluations", "N", "dt", "scheme"):
        assert saved[key] == cli[key], key
    assert saved["steps"] == sim.steps and saved["t_reached"] == sim.t


def test_a_config_dict_is_the_same_run_as_its_toml():
    config = strand.default_config("curvature2d")
    config["time"]["t_end"] = 0.004
    from_dict = strand.Simulation("curvature2d", config=config)
    from_file = strand.Simulation("curvature2d", set={"time.t_end": 0.004})
    from_dict.run()
    from_file.run()
    assert np.array_equal(table(from_dict), table(from_file))


def test_the_callback_gets_t_the_diagnostics_and_the_curves():
    seen = []
    sim = strand.Simulation("curvature3d", config=SOURCE / "share/configs/two_circles.toml")
    sim.run(until=0.01, every=0.0025, callback=lambda t, d, curves: seen.append((t, d, curves)))
    assert [t for t, _, _ in seen] == pytest.approx([0, 0.0025, 0.005, 0.0075, 0.01], abs=1e-12)
    t, d, curves = seen[-1]
    assert list(d) == sim.diagnostic_names[1:]
    assert [float(d[k]) for k in d] == list(table(sim)[-1, 1:])
    assert [c.name for c in curves] == ["filament_1", "filament_2"]
    for c, r0 in zip(curves, (1.0, 0.5)):
        assert c.points.shape == (64, 3)
        assert "kappa1" in c.point_data and c.point_data["kappa1"].shape == (64,)
        # A circle shrinking by curvature: r^2 = r0^2 - 2t about its fixed centre.
        centre = c.points.mean(axis=0)
        assert np.linalg.norm(c.points - centre, axis=1) == pytest.approx(np.sqrt(r0**2 - 2 * t), rel=1e-8)


def test_an_exception_in_the_callback_stops_the_run_which_continues_afterwards():
    def stop(t, d, curves):
        if t > 0.002:
            raise StopIteration("enough")

    sim = strand.Simulation("curvature2d", set={"time.t_end": 0.006})
    with pytest.raises(StopIteration, match="enough"):
        sim.run(every=0.001, callback=stop)
    assert 0.002 < sim.t < 0.006
    sim.run()
    whole = strand.Simulation("curvature2d", set={"time.t_end": 0.006})
    whole.run()
    assert np.array_equal(sim.state, whole.state)


def test_keyboard_interrupt_stops_the_run_cleanly_and_it_continues():
    sim = strand.Simulation("kirchhoff", config=SOURCE / "share/configs/rod.toml")  # Fig. 15: 3 s
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    timer.join()
    assert 0 < sim.t < 12.0 and np.isfinite(sim.state).all()
    stopped_at = sim.t
    sim.run(until=stopped_at + 0.01)
    assert sim.t == pytest.approx(stopped_at + 0.01, abs=2e-3)


def test_bad_input_is_a_config_error_with_the_runners_message(tmp_path):
    bad = SOURCE / "tests/bad_inputs/typo_key.toml"
    code, message = runner("--model", "curvature2d", "--config", str(bad))
    assert code == 2
    with pytest.raises(strand.ConfigError) as e:
        strand.Simulation("curvature2d", config=bad)
    assert str(e.value) == message
    code, message = runner("--model", "curvature2d", "--set", "time.dt=-1")
    with pytest.raises(strand.ConfigError) as e:
        strand.Simulation("curvature2d", set={"time.dt": -1})
    assert str(e.value) == message
    # A dict names itself, without lines.
    with pytest.raises(strand.ConfigError, match=r"^config dict: time.dt = -1.0: value must be > 0$"):
        config = strand.default_config("curvature2d")
        config["time"]["dt"] = -1.0
        strand.Simulation("curvature2d", config=config)
    assert issubclass(strand.ConfigError, ValueError) and issubclass(strand.ConfigError, strand.Error)


def test_an_unknown_model_is_a_plugin_error_with_the_runners_message():
    code, message = runner("--model", "no_such_model")
    assert code == 4
    with pytest.raises(strand.PluginError) as e:
        strand.Simulation("no_such_model")
    # The same line but for the folders searched, which start from the program's own folder.
    def without_folders(m):
        return m.split(" not in ")[0], m.split(";")[-1]

    assert without_folders(str(e.value)) == without_folders(message)


def test_a_blow_up_raises_blowup_with_the_last_good_state(tmp_path):
    bad = SOURCE / "tests/bad_inputs/blows_up.toml"
    code, message = runner("--model", "curvature2d", "--config", str(bad), "--output", str(tmp_path / "r"))
    assert code == 3
    sim = strand.Simulation("curvature2d", config=bad)
    with pytest.raises(strand.BlowUp) as e:
        sim.run()
    assert str(e.value) == message
    assert e.value.t == sim.t == 0.0 and e.value.steps == 0
    initial = strand.Simulation("curvature2d", config=bad)
    assert np.array_equal(e.value.state, initial.state)
    assert e.value.curves[0].points.shape == (64, 3)
    with pytest.raises(strand.Error, match="the run stopped"):
        sim.run()
    with pytest.raises(strand.Error, match="checkpoint: the run stopped"):
        sim.checkpoint(tmp_path / "saved")


def test_a_model_error_mid_run_raises_runfailed(monkeypatch, tmp_path):
    monkeypatch.setenv("STRAND_PLUGIN_PATH", FIXTURES)
    code, message = runner("--model", "throws_midrun", "--output", str(tmp_path / "r"))
    assert code == 5
    sim = strand.Simulation("throws_midrun")
    with pytest.raises(strand.RunFailed) as e:
        sim.run()
    assert str(e.value) == message and e.value.t == sim.t


def circle_config(points=None, n=64):
    curve = {"points": points} if points is not None else {"x": "cos(a)", "y": "sin(a)"}
    return {"grid": {"N": n, "period": 2 * np.pi}, "time": {"dt": 1e-4, "t_end": 0.01},
            "output": {"every": 0.005}, "curve": curve}


def close(a, b, tolerance):
    """Largest difference relative to the largest magnitude."""
    return np.abs(np.asarray(a) - np.asarray(b)).max() <= tolerance * np.abs(np.asarray(b)).max()


def test_a_numpy_circle_is_the_formula_circle():
    # The exact circle: kappa = 1, L = 2 pi, points on it at equal arclength. The formula's
    # curvature carries ~2e-11 of round-off (its fine-grid second derivative), the points ~1e-13.
    a = 2 * np.pi * np.arange(64) / 64
    circle = np.column_stack([np.cos(a), np.sin(a)])
    from_points = strand.Simulation("curvature2d", config=circle_config(circle))
    from_formula = strand.Simulation("curvature2d", config=circle_config())
    assert np.abs(from_points.fields["kappa"] - 1).max() < 1e-12
    assert np.abs(from_formula.fields["kappa"] - 1).max() < 1e-10
    assert from_points.scalars["L"] == pytest.approx(2 * np.pi, abs=1e-13)
    assert close(from_points.state, from_formula.state, 1e-10)
    exact = np.column_stack([np.cos(a), np.sin(a), np.zeros(64)])
    assert np.abs(from_points.curves[0].points - exact).max() < 1e-13
    assert np.abs(from_formula.curves[0].points - exact).max() < 1e-10
    from_points.run()
    from_formula.run()
    assert close(table(from_points), table(from_formula), 1e-10)
    length = from_points.diagnostics["L"]
    assert length == pytest.approx(2 * np.pi * np.sqrt(1 - 2 * from_points.diagnostics["t"]), rel=1e-10)


@pytest.mark.parametrize("model, dimension", [("curvature2d", 2), ("curvature3d", 3)])
def test_points_of_a_curve_in_any_parametrisation_are_reparametrised_like_its_formula(model, dimension):
    # Points equally spaced in a but not in arclength; interpolated spectrally they are the
    # curve, and reparametrised they give the formula's state to the formula's own round-off.
    x, y, z = "2*cos(a) + 0.3*cos(3*a)", "sin(a) + 0.2*sin(2*a)", "0.4*sin(a)"
    a = 2 * np.pi * np.arange(256) / 256
    points = np.column_stack([2 * np.cos(a) + 0.3 * np.cos(3 * a), np.sin(a) + 0.2 * np.sin(2 * a),
                              0.4 * np.sin(a)])[:, :dimension]
    formula = dict(zip("xyz"[:dimension], (x, y, z)))
    config = circle_config(n=128)
    config["curve"] = formula
    from_formula = strand.Simulation(model, config=config)
    config["curve"] = {"points": points}
    from_points = strand.Simulation(model, config=config)
    assert close(from_points.state, from_formula.state, 1e-10)
    assert close(from_points.curves[0].points, from_formula.curves[0].points, 1e-10)


def test_bad_points_are_config_errors():
    with pytest.raises(strand.ConfigError, match=r"config dict: curve.points = \[1.0, 1.0, 1.0, \.\.\. \(15 values\)\]: "
                                                  r"15 values are not a whole number of 2-D points"):
        strand.Simulation("curvature2d", config=circle_config(np.ones(15)))
    with pytest.raises(strand.ConfigError, match=r"7 points: the number of points must be even"):
        strand.Simulation("curvature2d", config=circle_config(np.ones((7, 2))))
    both = circle_config(np.ones((8, 2)))
    both["curve"]["x"] = "cos(a)"
    with pytest.raises(strand.ConfigError, match="curve.x and curve.points both given"):
        strand.Simulation("curvature2d", config=both)


def test_points_of_the_wrong_shape_dtype_or_finiteness_are_config_errors_naming_key_and_shape():
    # Issue 25: an M x 3 array for a 2-D model was flattened and read as another curve (L = 437).
    a = 2 * np.pi * np.arange(64) / 64
    helix = np.column_stack([np.cos(a), np.sin(a), a])
    with pytest.raises(strand.ConfigError, match=r"^config dict: curve.points: an array of shape \(64, 3\): this "
                                                  r"model's curves are 2-D, give an M x 2 array"):
        strand.Simulation("curvature2d", config=circle_config(helix))
    with pytest.raises(strand.ConfigError, match=r"curve.points: an array of shape \(64, 2\): this model's curves "
                                                  r"are 3-D, give an M x 3 array"):
        strand.Simulation("curvature3d", config=circle_config(helix[:, :2]))
    with pytest.raises(strand.ConfigError, match=r"shape \(4, 4, 2\)"):
        strand.Simulation("curvature2d", config=circle_config(np.ones((4, 4, 2))))
    circle = np.column_stack([np.cos(a), np.sin(a)])
    circle[3, 1] = np.nan
    with pytest.raises(strand.ConfigError, match=r"curve.points: value 7 is nan: every value must be finite"):
        strand.Simulation("curvature2d", config=circle_config(circle))
    with pytest.raises(strand.ConfigError, match=r"curve.points: an array of dtype complex128: must be real numbers"):
        strand.Simulation("curvature2d", config=circle_config(np.ones((8, 2)) * 1j))
    with pytest.raises(strand.ConfigError, match=r"curve.points: an array of dtype <U1: must be real numbers"):
        strand.Simulation("curvature2d", config=circle_config([["a", "b"]] * 8))
    with pytest.raises(strand.ConfigError, match=r"set: curve.points: an array of shape \(64, 3\)"):
        strand.Simulation("curvature2d", config=circle_config(helix[:, :2]), set={"curve.points": helix})


def test_every_error_the_module_raises_is_a_strand_error(tmp_path):
    with pytest.raises(strand.ConfigError, match=r"grid.N = 1208925819614629174706176: an integer beyond 64 bits"):
        strand.Simulation("curvature2d", config={"grid": {"N": 2**80}})
    with pytest.raises(strand.ConfigError, match=r"grid.N = 1208925819614629174706176: an integer beyond 64 bits"):
        strand.Simulation("curvature2d", set={"grid.N": 2**80})
    sim = strand.Simulation("curvature2d", set={"time.t_end": 0.002})
    with pytest.raises(strand.ConfigError, match=r"^run\(until = nan\): must be a finite time$"):
        sim.run(until=float("nan"))
    with pytest.raises(strand.ConfigError, match=r"^run\(every = -1(\.0)?\): must be a finite time > 0$"):
        sim.run(every=-1.0)
    sim.run()
    sim.checkpoint(tmp_path / "saved")
    damaged = bytearray((tmp_path / "saved" / "checkpoint.bin").read_bytes())
    damaged[len(damaged) // 2] ^= 0xFF
    (tmp_path / "saved" / "checkpoint.bin").write_bytes(bytes(damaged))
    with pytest.raises(strand.ConfigError, match="checkpoint.bin: "):  # before: MemoryError at some bytes
        strand.Simulation.restart(tmp_path / "saved")
    with pytest.raises(strand.ConfigError, match=r"is not a model name"):
        strand.Simulation("a/../../evil")


def test_a_checkpoint_into_a_folder_a_runner_holds_is_refused_naming_its_pid(tmp_path):
    env = dict(os.environ, STRAND_PLUGIN_PATH=FIXTURES)
    out = tmp_path / "held"
    proc = subprocess.Popen([RUNNER, "-q", "-m", "slow_steps", "-o", str(out)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(1200):
            if (out / "checkpoint.bin").exists():
                break
            time.sleep(0.05)
        sim = strand.Simulation("curvature2d", set={"time.t_end": 0.002})
        sim.run()
        with pytest.raises(strand.ConfigError, match=rf"is in use by another run \(process {proc.pid}\)"):
            sim.checkpoint(out)
    finally:
        proc.kill()
        proc.wait()
    sim.checkpoint(out)  # the holder is gone: its lock went with it


def test_two_simulations_in_two_threads_give_the_serial_results():
    def make():
        return strand.Simulation("kirchhoff", config=SOURCE / "share/configs/rod.toml", set={"time.t_end": 0.1})

    serial = make()
    serial.run()
    sims = [make(), make()]
    threads = [threading.Thread(target=s.run) for s in sims]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in sims:
        assert np.array_equal(table(s), table(serial))


def test_the_gil_is_released_while_the_kernel_steps():
    # While a run (about half a second: Fig. 15 to t = 2) goes on in a thread, this thread keeps running Python:
    # the longest pause between its iterations stays far below the run's length.
    sim = strand.Simulation("kirchhoff", config=SOURCE / "share/configs/rod.toml", set={"time.t_end": 2.0})
    span = {}

    def work():
        span["start"] = time.perf_counter()
        sim.run()
        span["end"] = time.perf_counter()

    thread = threading.Thread(target=work)
    stamps = []
    thread.start()
    while thread.is_alive():
        stamps.append(time.perf_counter())
    thread.join()
    inside = np.array([s for s in stamps if span["start"] < s < span["end"]])
    length = span["end"] - span["start"]
    assert length > 0.1
    gaps = np.diff(np.concatenate([[span["start"]], inside, [span["end"]]]))
    assert gaps.max() < 0.5 * length


def test_stiff_spectrum_of_curve_shortening_is_minus_the_squared_wavenumber():
    # curvature2d's stiff part is kappa_ss: per mode -(2 pi k / L)^2, L the state's length.
    sim = strand.Simulation("curvature2d", set={"grid.N": 32})
    (block,) = sim.stiff_spectrum()
    k = np.arange(block.shape[0])
    assert np.allclose(block[:, 0], -(2 * np.pi * k / sim.scalars["L"]) ** 2, rtol=1e-12)


def test_vortex_sheet_stiff_spectrum_is_dispersive_with_the_three_halves_power():
    sim = strand.Simulation("vortex_sheet", set={"grid.N": 64})
    (block,) = sim.stiff_spectrum()
    assert np.abs(block.real).max() == 0
    y = np.abs(block[1:20].imag).max(axis=1)
    assert np.allclose(y / y[0], np.arange(1, 20) ** 1.5, rtol=1e-12)


def test_schemes_tables_are_consistent():
    # First-order conditions, independent of how the tables were derived: sum a_j = 0 and
    # -sum j a_j = sum b_j = sum c_j (multistep); sum b = sum be = 1 and the rows sum to c (ARK).
    kinds = {}
    for s in strand.schemes():
        kinds[s["kind"]] = kinds.get(s["kind"], 0) + 1
        if s["kind"] == "multistep":
            a, b, c = (np.array(s[x]) for x in "abc")
            j = np.arange(len(a))
            assert abs(a.sum()) < 1e-14 and np.allclose([-(j * a).sum(), b.sum()], c.sum())
        elif s["kind"] == "additive_rk":
            assert abs(sum(s["b"]) - 1) < 1e-12 and abs(sum(s["be"]) - 1) < 1e-12
            assert np.allclose(np.array(s["ai"]).sum(axis=1), s["c"], atol=1e-12)
            assert np.allclose(np.array(s["ae"]).sum(axis=1), s["c"], atol=1e-12)
    assert kinds == {"multistep": 6, "additive_rk": 4, "explicit_rk": 1}


def folder_files(folder):
    """Every file of an output folder, relative path -> bytes (not the lock, which holds a PID)."""
    out = {}
    for root, _, files in os.walk(folder):
        for name in files:
            if name == ".strand.lock":
                continue
            path = Path(root) / name
            out[str(path.relative_to(folder))] = path.read_bytes()
    return out


@pytest.mark.parametrize("model, config, assignments", [
    ("curvature2d", None, ["time.t_end=0.01", "output.every=0.004"]),
    ("kirchhoff", SOURCE / "share/configs/rod.toml", ["time.t_end=0.02", "output.every=0.01", "output.csv=true"]),
])
def test_output_writes_the_runners_folder_byte_for_byte_but_the_wall_time(tmp_path, model, config, assignments):
    args = [a for s in assignments for a in ("--set", s)]
    overrides = {k: v == "true" if v in ("true", "false") else float(v)
                 for k, v in (a.split("=", 1) for a in assignments)}
    code, message = runner("--model", model, *(["--config", str(config)] if config else []), *args,
                           "--output", str(tmp_path / "cli"))
    assert code == 0, message
    sim = strand.Simulation(model, config=config, set=overrides, output=tmp_path / "py")
    sim.run()
    cli, py = folder_files(tmp_path / "cli"), folder_files(tmp_path / "py")
    assert sorted(py) == sorted(cli)
    assert any(name.endswith(".vtp") for name in py) and "checkpoint.bin" in py
    assert any(name.endswith(".csv") and name.startswith("snapshots") for name in py) == ("output.csv=true" in assignments)
    for name in cli:
        if name != "run.json":
            assert py[name] == cli[name], name
    a, b = json.loads(py["run.json"]), json.loads(cli["run.json"])
    assert a.pop("wall_seconds") >= 0 and b.pop("wall_seconds") >= 0
    assert a == b
    # The folder read back: the simulation's diagnostics and curves, to the bit.
    run = strand.load(tmp_path / "py")
    assert run.source == "vtp" and list(run.diagnostics) == list(sim.diagnostics)
    for name, column in sim.diagnostics.items():
        assert np.array_equal(run.diagnostics[name], column), name
    last = run.snapshots[-1]
    assert last.t == sim.t
    for loaded, live in zip(last.curves, sim.curves, strict=True):
        assert (loaded.name, loaded.closed) == (live.name, live.closed)
        assert np.array_equal(loaded.points, live.points)
        assert list(loaded.point_data) == list(live.point_data) and list(loaded.vectors) == list(live.vectors)
        for name in live.point_data:
            assert np.array_equal(loaded.point_data[name], live.point_data[name]), name
        for name in live.vectors:  # written at single precision (share/docs/output.md)
            assert loaded.vectors[name].dtype == np.float64
            assert np.array_equal(loaded.vectors[name], live.vectors[name].astype(np.float32)), name


def test_output_refuses_a_folder_holding_another_run(tmp_path):
    strand.Simulation("curvature2d", set={"time.t_end": 0.002}, output=tmp_path / "x").run()
    with pytest.raises(strand.ConfigError, match="holds a run of another configuration"):
        strand.Simulation("curvature2d", set={"time.t_end": 0.002, "grid.N": 64}, output=tmp_path / "x")


def test_step_t_dt_steps_config_and_repr():
    sim = strand.Simulation("curvature2d", set={"time.t_end": 0.01})
    assert (sim.t, sim.steps, sim.dt) == (0.0, 0, 0.00025)
    assert sim.step() == sim.t == 0.00025 and sim.steps == 1
    sim.step()
    assert sim.t == 0.0005 and sim.steps == 2
    # Steps are the run's steps: two of them end where a run to 0.002 ends.
    whole = strand.Simulation("curvature2d", set={"time.t_end": 0.01})
    whole.run(until=0.0005)
    assert np.array_equal(sim.state, whole.state)
    assert isinstance(sim.config, dict) and sim.config["time"]["dt"] == 0.00025 and sim.config["grid"]["N"] == 128
    assert sim.config_toml.startswith("# resolved configuration of a curvature2d run")
    assert tomllib.loads(sim.config_toml) == sim.config
    assert repr(sim).startswith("<strand.Simulation curvature2d: N = 128, sbdf4 dt = 0.00025, t = 0.0005 of 0.01 "
                                "after 2 steps")
    assert list(sim.diagnostics)[0] == "t" and sim.diagnostics["t"][-1] == 0.0005


def test_diagnostics_table_is_a_dataframe_of_the_simulations_and_the_loaders_diagnostics(tmp_path):
    pandas = pytest.importorskip("pandas")
    sim = strand.Simulation("curvature2d", set={"time.t_end": 0.002, "output.diagnostics_every": 0.0005},
                            output=tmp_path / "x")
    sim.run()
    for diagnostics, table in ((sim.diagnostics, sim.diagnostics_table()),
                               (strand.load(tmp_path / "x").diagnostics, strand.load(tmp_path / "x").diagnostics_table())):
        assert isinstance(table, pandas.DataFrame)
        assert list(table.columns) == list(diagnostics) and list(table.columns)[0] == "t"
        assert len(table) == len(diagnostics["t"]) == 5
        for name, values in diagnostics.items():
            assert np.array_equal(table[name].to_numpy(), values)


def test_diagnostics_table_without_pandas_is_a_strand_error_naming_the_package(monkeypatch):
    import builtins
    real_import = builtins.__import__

    def no_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ModuleNotFoundError("No module named 'pandas'", name="pandas")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    sim = strand.Simulation("curvature2d", set={"time.t_end": 0.002})
    with pytest.raises(strand.MissingDependency, match="needs pandas.*python3-pandas") as raised:
        sim.diagnostics_table()
    assert isinstance(raised.value, strand.Error)
