"""The Python package against the CLI (the same library behind both), with references that do
not come from the binding itself: the CLI's own files, a fresh engine, sequential runs."""
import csv
import json
import os
import shutil
import subprocess
import threading

import numpy as np
import pytest

import luxgrid

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OFFICE = os.path.join(ROOT, "examples", "office.json")
CLI = os.environ.get("LUXGRID_CLI", os.path.join(ROOT, "build", "luxgrid"))


def strip(summary):
    s = dict(summary)
    s.pop("timing_ms", None)
    return s


@pytest.fixture(scope="module")
def office():
    return luxgrid.load_scene(OFFICE)


@pytest.fixture(scope="module")
def office_results(office):
    return luxgrid.Engine(office).compute()


def test_values_equal_the_cli_files(tmp_path, office_results):
    subprocess.run([CLI, "compute", OFFICE, "-o", str(tmp_path / "out"), "-q"], check=True, stdout=subprocess.DEVNULL)
    cli = json.load(open(tmp_path / "out" / "summary.json"))
    assert strip(office_results.summary) == strip(cli)
    for name in office_results.faces:
        face = office_results.face(name)
        rows = list(csv.DictReader(open(tmp_path / "out" / f"{name}.csv")))
        nv, nu = face.direct.shape
        assert len(rows) == nv * nu
        # The CSV prints each float32 in the shortest text that reads back exactly.
        direct = np.array([np.float32(r["direct_lux"]) for r in rows], dtype=np.float32).reshape(nv, nu)
        indirect = np.array([np.float32(r["indirect_lux"]) for r in rows], dtype=np.float32).reshape(nv, nu)
        assert np.array_equal(face.direct, direct), name
        assert np.array_equal(face.indirect, indirect), name
        assert np.allclose(face.x.ravel(), [float(r["x"]) for r in rows], atol=1e-6)
        assert np.allclose(face.z.ravel(), [float(r["z"]) for r in rows], atol=1e-6)


def test_face_arrays_are_views_without_a_copy(office_results):
    face = office_results.face("floor")
    a, b = face.direct, face.direct
    assert a.dtype == np.float32 and a.ndim == 2
    assert np.shares_memory(a, b), "two reads of .direct must view the same buffer"
    assert np.array_equal(face.lux, face.direct + face.indirect)
    assert not np.isnan(face.lux).any()  # a box room has no absent cells


def test_pose_update_equals_a_fresh_engine(office):
    engine = luxgrid.Engine(office)
    engine.set_luminaire_pose(0, [2.0, 1.2, 2.6], [0.0, 10.0, 30.0])
    engine.set_luminaire_flux(1, None, 0.5)
    moved = engine.compute().summary
    d = office.to_dict()
    d["luminaires"][0]["position"] = [2.0, 1.2, 2.6]
    d["luminaires"][0]["rotation_deg"] = [0.0, 10.0, 30.0]
    d["luminaires"][1]["multiplier"] = 0.5
    fresh = luxgrid.Engine(luxgrid.Scene.from_dict(d, os.path.dirname(OFFICE), office.name)).compute().summary
    assert strip(moved) == strip(fresh)


def test_errors_carry_the_cli_message(tmp_path):
    bad = json.load(open(OFFICE))
    bad["texel_size"] = -0.05
    path = tmp_path / "bad.json"
    json.dump(bad, open(path, "w"))
    shutil.copytree(os.path.join(ROOT, "examples", "luminaires"), tmp_path / "luminaires")
    cli = subprocess.run([CLI, "compute", str(path), "-o", str(tmp_path / "o")], capture_output=True, text=True)
    assert cli.returncode == 2
    message = cli.stderr.strip().removeprefix("luxgrid: error: ")
    with pytest.raises(luxgrid.InputError) as e:
        luxgrid.load_scene(str(path))
    assert str(e.value) == message
    assert isinstance(e.value, ValueError) and isinstance(e.value, luxgrid.Error)
    with pytest.raises(luxgrid.InputError, match="no such device|no device name contains"):
        luxgrid.Engine(luxgrid.load_scene(OFFICE), device="no-such-device-anywhere")


def test_engines_in_two_threads(office):
    sequential = [strip(luxgrid.Engine(office).compute().summary) for _ in range(2)]
    out = [None, None]

    first = office.to_dict()["luminaires"][0]

    def work(i):
        e = luxgrid.Engine(office)
        e.set_luminaire_pose(0, [first["position"][0] + 0.5 * (i + 1), 1.0, 2.6], [0, 0, 0])
        e.compute()
        e.set_luminaire_pose(0, first["position"], first["rotation_deg"])  # back: the scene's own pose
        out[i] = strip(e.compute().summary)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == sequential


GRID = {"/luminaires/0/position/0": [1.0, 2.0, -5], "/reflectance/walls": [0.3, 0.5]}


def test_sweep_equals_the_cli_sweep_and_reports_bad_variants(tmp_path):
    df = luxgrid.sweep(OFFICE, GRID)
    sets = [f"{p}={','.join(json.dumps(v) for v in vals)}" for p, vals in GRID.items()]
    args = [CLI, "sweep", OFFICE, "-o", str(tmp_path / "s.jsonl"), "-q"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)
    lines = [json.loads(l) for l in open(tmp_path / "s.jsonl")]
    assert len(df) == len(lines) == 6
    for (_, row), line in zip(df.iterrows(), lines):
        for p in GRID:
            assert row[p] == line["set"][p]
        if "error" in line:
            assert row["error"] == line["error"]
            assert "/luminaires/0/position: outside the room" in row["error"]
        else:
            assert row["error"] is None
            assert row["workplane.mean_lux"] == line["summary"]["workplane"]["mean_lux"]
            assert row["utilance"] == line["summary"]["utilance"]
            # The example's design checks become columns (contract: areas.<name>.<key> and
            # observers.<name>.UGR).
            areas, observers = line["summary"]["areas"], line["summary"]["observers"]
            assert row["areas.desk-1.Em"] == areas["desk-1"]["Em"]
            assert row["areas.room.U0z"] == areas["room"]["U0z"]
            assert row["observers.seat-1.UGR"] == observers["seat-1"]["UGR"]
    assert df["error"].notna().sum() == 2


def test_sweep_on_a_two_worker_local_cluster_equals_in_process():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = luxgrid.sweep(OFFICE, GRID, client=client)
    local = luxgrid.sweep(OFFICE, GRID)
    assert remote.equals(local)


def test_a_photometry_cache_reads_each_file_once(office):
    cache = luxgrid.PhotometryCache()
    d = office.to_dict()
    a = luxgrid.Scene.from_dict(d, os.path.dirname(OFFICE), office.name, cache)
    assert len(cache) == 2  # the office uses two photometric files
    b = luxgrid.Scene.from_dict(d, os.path.dirname(OFFICE), office.name, cache)
    assert len(cache) == 2
    assert a.geometry_key() == b.geometry_key() == office.geometry_key()


def test_read_photometry_gives_the_model():
    p = luxgrid.read_photometry(os.path.join(ROOT, "examples", "luminaires", "downlight.ies"))
    assert p["candela"].shape == (len(p["c_deg"]), len(p["gamma_deg"]))
    assert p["c_deg"][0] == 0 and p["c_deg"][-1] == 360 and p["gamma_deg"][-1] == 180
    assert float(p["candela"].max()) == pytest.approx(p["max_cd"], rel=1e-6)


def test_the_radiosity_exchange_is_an_engine_option(office):
    # The same room by the dense and the hierarchical exchange: summary.json says which ran, and
    # the working plane's mean agrees to the hierarchy's tolerance (1 %; measured 0.1 %).
    d = office.to_dict()
    d["indirect"] = "radiosity"
    for area in d.get("areas", []):
        area.get("requirements", {}).pop("UGR_L", None)
    scene = luxgrid.Scene.from_dict(d, os.path.dirname(OFFICE), office.name)
    dense = luxgrid.Engine(scene, exchange="dense").compute().summary
    hier = luxgrid.Engine(scene, exchange="hierarchical").compute().summary
    assert dense["radiosity"]["exchange"] == "dense" and "links" not in dense["radiosity"]
    assert hier["radiosity"]["exchange"] == "hierarchical" and hier["radiosity"]["links"] > 0
    assert hier["radiosity"]["tolerance"] == 0.01
    assert abs(hier["workplane"]["mean_lux"] / dense["workplane"]["mean_lux"] - 1) < 0.01
    with pytest.raises(luxgrid.InputError, match="exchange: expected 'auto', 'dense' or 'hierarchical'"):
        luxgrid.Engine(scene, exchange="sparse")
