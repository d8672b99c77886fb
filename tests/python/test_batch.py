"""wheelset_kin.batch(): the rows of the CLI's batch (summary.jsonl), serially, on threads and on
a Dask cluster of two worker processes. The reference is the CLI's own batch of the same manifest
(a second path to the same rows) and, for the cone, EN 15302's closed form (reference wheel B, a
1:40 cone, on rail A at 1:40: delta r = 2 y / 40, tan gamma_e = 0.025)."""

import json
import subprocess

import pytest

import wheelset_kin as wk


@pytest.fixture(scope="module")
def manifest(tmp_path_factory, profile_dir):
    folder = tmp_path_factory.mktemp("batch")
    p = profile_dir
    rows = [
        "id,wheel,rail,gauge,inclination,chainage_m",
        f"s1002,{p}/S1002.csv,{p}/UIC60.csv,1435,40,0",
        f"coneB,{p}/EN15302_WheelB.csv,{p}/EN15302_RailA.csv,1435,40,50",
        f"wheelA_1:20,{p}/EN15302_WheelA.csv,{p}/UIC60.csv,1437,20,100",
        f"swapped,{p}/UIC60.csv,{p}/S1002.csv,,,150",
        f"missing,{folder}/nowhere.csv,{p}/UIC60.csv,,,200",
    ]
    path = folder / "pairs.csv"
    path.write_text("\n".join(rows) + "\n")
    return path


@pytest.fixture(scope="module")
def serial(manifest):
    return wk.batch(str(manifest), jobs=1, analyses="en15302")


def cli_rows(cli, manifest, out, analyses):
    subprocess.run(
        [cli, "batch", "--manifest", str(manifest), "--out", str(out), "--analyses", analyses,
         "--no-plots", "--quiet"],
        check=True,
    )
    return [json.loads(line) for line in (out / "summary.jsonl").read_text().splitlines()]


def test_rows_equal_the_cli_batch(cli, manifest, serial, tmp_path):
    assert serial == cli_rows(cli, manifest, tmp_path / "out", "en15302")
    by_id = {r["id"]: r for r in serial}
    assert [r["id"] for r in serial] == ["s1002", "coneB", "wheelA_1:20", "swapped", "missing"]
    for c in by_id["coneB"]["conicity"]:
        assert c["en15302_nonlinear"] == pytest.approx(0.025, abs=1e-6)
    assert by_id["swapped"]["status"] == "error"
    assert "upside down" in by_id["swapped"]["message"]
    assert "profile file not found" in by_id["missing"]["message"]


def test_exact_3d_rows_equal_the_cli_batch(cli, profile_dir, tmp_path):
    path = tmp_path / "one.csv"
    path.write_text(f"wheel,rail\n{profile_dir}/S1002.csv,{profile_dir}/UIC60.csv\n")
    rows = wk.batch(str(path), jobs=1)
    assert rows == cli_rows(cli, path, tmp_path / "out", "all")
    assert all(c["exact_3d"] is not None for c in rows[0]["conicity"])


def test_threads_give_the_serial_rows(manifest, serial):
    assert wk.batch(str(manifest), jobs=3, analyses="en15302") == serial


def test_file_patterns_pair_every_wheel_with_every_rail(profile_dir):
    rows = wk.batch(
        wheels=str(profile_dir / "EN15302_Wheel[AB].csv"),
        rails=str(profile_dir / "UIC6*.csv"),
        analyses="en15302",
    )
    assert [r["id"] for r in rows] == [
        "EN15302_WheelA@UIC60",
        "EN15302_WheelA@UIC60_10228",
        "EN15302_WheelB@UIC60",
        "EN15302_WheelB@UIC60_10228",
    ]


def test_bad_manifest_and_settings_raise_input_errors(tmp_path, manifest):
    bad = tmp_path / "bad.csv"
    bad.write_text("wheel,rail,gauge\nw.csv,r.csv,wide\n")
    with pytest.raises(wk.InputError, match=r"bad\.csv:2: column gauge: 'wide' is not a number"):
        wk.batch(str(bad))
    with pytest.raises(ValueError, match="analyses must be"):
        wk.batch(str(manifest), analyses="everything")


def test_dask_cluster_gives_the_serial_rows(manifest, serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        rows = wk.batch(str(manifest), client=client, analyses="en15302")
    assert rows == serial
