"""Network files: exact round trips, and one clear NetworkFileError for every bad file."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from network_cases import mixed_population

from evbots.networks import initial_network, mutate, random_network
from evbots.networks.files import (
    NetworkFileError,
    load_network_json,
    load_networks,
    load_population,
    save_network_json,
    save_population,
)


@pytest.fixture
def nets():
    rng = np.random.default_rng(0)
    base = initial_network(rng, n_inputs=6, n_internal=8)
    grown = base
    for g in range(10):
        grown = mutate(grown, rng, generation=g + 1)
    return [*mixed_population(21), base, grown]


def test_binary_population_round_trips_exactly(tmp_path, nets):
    path = tmp_path / "pop.evnet"
    save_population(path, nets)
    back = load_population(path)
    assert len(back) == len(nets)
    assert all(a.equals(b) for a, b in zip(nets, back, strict=True))
    assert load_networks(path)[3].equals(nets[3])


def test_binary_format_is_compact(tmp_path):
    net = initial_network(np.random.default_rng(1))
    path = tmp_path / "one.evnet"
    save_population(path, [net])
    # 12 bytes per connection plus small per-neuron arrays, far below the dense 405 kB
    assert path.stat().st_size < 12 * net.n_connections + 32 * net.n_neurons + 6000


def test_json_controller_round_trips_exactly(tmp_path, nets):
    for i, net in enumerate(nets):
        path = tmp_path / f"c{i}.json"
        save_network_json(path, net)
        assert load_network_json(path).equals(net)
        assert load_networks(path)[0].equals(net)
    doc = json.loads((tmp_path / "c0.json").read_text())
    assert doc["format"] == "evbots-network" and doc["version"] == 1
    assert doc["neurons"][0]["id"] == doc["n_inputs"]


def test_writing_leaves_no_temporary_files(tmp_path, nets):
    save_population(tmp_path / "a.evnet", nets)
    save_network_json(tmp_path / "a.json", nets[0])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.evnet", "a.json"]


def rewrite(path, **changes):
    """Rewrite a binary file with some arrays replaced (None deletes)."""
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    for k, v in changes.items():
        if v is None:
            del arrays[k]
        else:
            arrays[k] = v
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    path.write_bytes(buf.getvalue())


def binary_faults():
    return [
        ("version", lambda p, a: rewrite(p, version=np.array([2])), "unsupported format version 2"),
        ("magic", lambda p, a: rewrite(p, magic=np.frombuffer(b"OTHER", np.uint8)), "bad magic"),
        ("missing", lambda p, a: rewrite(p, conn_w=None), "missing arrays: conn_w"),
        ("unknown", lambda p, a: rewrite(p, extra=np.zeros(1)), "unknown arrays: extra"),
        ("nan", lambda p, a: rewrite(p, conn_w=np.where(a, np.nan, 0.0)), "non-finite weight"),
        (
            "inf bias",
            lambda p, a: rewrite(p, bias=np.full(np.load(p)["bias"].size, np.inf)),
            "non-finite weight",
        ),
        ("shape", lambda p, a: rewrite(p, conn_w=np.zeros(3)), "array 'conn_w' must have"),
        ("dtype", lambda p, a: rewrite(p, types=np.zeros(3)), "array 'types' must be int8"),
        (
            "source",
            lambda p, a: rewrite(p, conn_src=np.full(a.size, 999, np.int32)),
            "out of range",
        ),
        ("invalid", lambda p, a: rewrite(p, outputs=np.zeros((1, 2), np.int64)), "network 0:"),
        ("truncated", lambda p, a: p.write_bytes(p.read_bytes()[:700]), "truncated or corrupt"),
        ("garbage", lambda p, a: p.write_bytes(b"\x00garbage" * 50), "not an evbots"),
        ("pickle", lambda p, a: rewrite(p, types=np.array([object()], dtype=object)), "corrupt"),
    ]


@pytest.mark.parametrize(
    "name, spoil, message", binary_faults(), ids=[f[0] for f in binary_faults()]
)
def test_bad_binary_files_raise_one_clear_error(tmp_path, name, spoil, message):
    net = initial_network(np.random.default_rng(2), n_inputs=4, n_internal=3)
    path = tmp_path / "bad.evnet"
    save_population(path, [net])
    with np.load(path) as z:
        conn_w = z["conn_w"]
    spoil(path, np.ones(conn_w.size, dtype=bool))
    with pytest.raises(NetworkFileError) as info:
        load_networks(path)
    text = str(info.value)
    assert text.startswith(str(path)) and message in text and "\n" not in text


def json_faults():
    def edit(fn):
        def spoil(doc):
            fn(doc)
            return json.dumps(doc)

        return spoil

    return [
        ("version", edit(lambda d: d.update(version=7)), "unsupported format version 7"),
        ("format", edit(lambda d: d.update(format="x")), "not an evbots network"),
        ("unknown", edit(lambda d: d.update(colour=1)), "unknown fields ['colour']"),
        ("type", edit(lambda d: d["neurons"][0].update(type="tanh")), "unknown unit type"),
        (
            "nan",
            lambda d: json.dumps(d).replace(
                '"bias": ' + json.dumps(d["neurons"][0]["bias"]), '"bias": NaN', 1
            ),
            "non-finite weight",
        ),
        ("source", edit(lambda d: d["neurons"][0]["inputs"].append([99, 1.0])), "out of range"),
        ("id", edit(lambda d: d["neurons"][0].update(id=0)), "'id' must be"),
        ("delay", edit(lambda d: d["neurons"][0].update(delay=9)), "delays must be in 0..5"),
        ("outputs", edit(lambda d: d.update(outputs=[0, 1])), "outputs must be two distinct"),
        ("missing", edit(lambda d: d["neurons"][1].pop("inputs")), "missing field 'inputs'"),
        ("truncated", lambda d: json.dumps(d)[:100], "invalid JSON"),
        ("not object", lambda d: "[1, 2]", "must be an object"),
    ]


@pytest.mark.parametrize("name, spoil, message", json_faults(), ids=[f[0] for f in json_faults()])
def test_bad_json_controllers_raise_one_clear_error(tmp_path, name, spoil, message):
    net = initial_network(np.random.default_rng(3), n_inputs=4, n_internal=3)
    path = tmp_path / "bad.json"
    save_network_json(path, net)
    path.write_text(spoil(json.loads(path.read_text())))
    with pytest.raises(NetworkFileError) as info:
        load_networks(path)
    text = str(info.value)
    assert text.startswith(str(path)) and message in text and "\n" not in text


def test_missing_file_is_a_network_file_error(tmp_path):
    with pytest.raises(NetworkFileError, match="cannot read file"):
        load_networks(tmp_path / "nope.evnet")


@settings(deadline=None, max_examples=20)
@given(seed=st.integers(0, 2**32 - 1), n_internal=st.integers(0, 10), mutations=st.integers(0, 8))
def test_any_mutated_network_round_trips_through_both_formats(
    tmp_path_factory, seed, n_internal, mutations
):
    rng = np.random.default_rng(seed)
    net = random_network(rng, 3, n_internal)
    for g in range(mutations):
        net = mutate(net, rng, generation=g + 1)
    d = tmp_path_factory.mktemp("rt")
    save_population(d / "p.evnet", [net, net])
    save_network_json(d / "c.json", net)
    assert all(n.equals(net) for n in load_population(d / "p.evnet"))
    assert load_network_json(d / "c.json").equals(net)
