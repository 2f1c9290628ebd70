"""--shard K/N of csg-build, csg-localize and csg-search (for Slurm arrays, GNU parallel) and
csg-search --summarize: the shards of a run hold every scene exactly once, their outputs together
are the outputs of one run, and the merged table is its table. (Tools only; run by pytest.)"""
import collections

import pytest

from conftest import APARTMENT, ROOT, tool

HOUSES = ROOT / "tests/data/jsonl/houses.jsonl"   # two houses and a bad line
ASSETS = ROOT / "tests/data/jsonl/asset-database.json"
OFFICE = ROOT / "tests/data/spark_dsg/office_dsg.json"
INPUTS = [APARTMENT, HOUSES, OFFICE]


def lines(text):
    return [s for s in text.splitlines() if s.strip()]


def test_csg_build_shards_partition_the_scenes():
    def ids(*extra):
        p = tool("csg-build", *INPUTS, "--asset-db", ASSETS, "--summary", "json", *extra, check=False)
        assert p.returncode == 1  # the bad line fails in every shard that reads the file
        return [s for s in lines(p.stdout) if '"scene"' in s]

    full = ids()
    assert len(full) == 4  # apartment, two houses, office
    shards = [ids("--shard", f"{k}/3") for k in (1, 2, 3)]
    assert collections.Counter(sum(shards, [])) == collections.Counter(full)
    assert all(shards), "every shard of 4 scenes in 3 inputs gets one"


def test_csg_localize_shards_give_the_same_lines():
    args = [*INPUTS, "--asset-db", ASSETS, "-t", "mug", "-t", "towel", "-q"]

    def run(*extra):
        p = tool("csg-localize", *args, *extra, check=False)
        assert p.returncode == 1, p.stderr  # the bad line of houses.jsonl
        return lines(p.stdout)

    full = run()
    assert len(full) == 4 * 2
    parts = [run("--shard", f"{k}/2") for k in (1, 2)]
    assert sorted(parts[0] + parts[1]) == sorted(full)
    assert parts[0] and parts[1]


def test_csg_search_shards_and_summarize(tmp_path):
    args = [APARTMENT, OFFICE, APARTMENT, "--policies", "frontier,random", "--episodes-per-scene", 2, "--quiet"]
    full = tool("csg-search", *args, "--out", tmp_path / "all.jsonl")
    outs = []
    for k in (1, 2):
        out = tmp_path / f"part{k}.jsonl"
        tool("csg-search", *args, "--shard", f"{k}/2", "--out", out)
        outs.append(out)
    merged = lines(outs[0].read_text()) + lines(outs[1].read_text())
    assert sorted(merged) == sorted(lines((tmp_path / "all.jsonl").read_text()))
    summary = tool("csg-search", "--summarize", *outs, "--summary", tmp_path / "table.md")
    assert summary.stdout == full.stdout
    assert (tmp_path / "table.md").read_text() == full.stdout
    assert tool("csg-search", "--summarize", tmp_path / "all.jsonl").stdout == full.stdout


@pytest.mark.parametrize("bad", ["0/2", "3/2", "1/0", "a/b", "1-2", "1/2/3"])
def test_bad_shard_is_a_usage_error(bad):
    p = tool("csg-build", APARTMENT, "--shard", bad, check=False)
    assert p.returncode == 2 and "--shard" in p.stderr


def test_summarize_names_the_bad_line(tmp_path):
    f = tmp_path / "e.jsonl"
    f.write_text('{"room_type": "kitchen", "policy": "frontier", "success": true, "shortest_path_length": 2.0, "path_length": 4.0}\n{"policy": 1}\n')
    p = tool("csg-search", "--summarize", f, check=False)
    assert p.returncode == 4 and f"{f}:2" in p.stderr
