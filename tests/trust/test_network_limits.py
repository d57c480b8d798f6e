"""Network files (issue 12): memory bounded before allocation whatever a file claims;
deep or huge-number JSON refused in one line."""

from __future__ import annotations

import io
import json
import tracemalloc
import zipfile

import numpy as np
import pytest

from evbots.networks.files import (
    MAX_DENSE_CELLS,
    NetworkFileError,
    _population_arrays,
    load_networks,
    network_to_json,
    save_networks,
)
from evbots.networks.initial import initial_network


def _net():
    return initial_network(np.random.default_rng(0), n_internal=3)


def _peak(fn):
    tracemalloc.start()
    try:
        fn()
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return peak


def test_array_header_declaring_more_than_it_stores_is_refused_without_allocating(tmp_path):
    arrays = _population_arrays([_net()])
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    # rewrite conn_w's .npy header to claim 10^11 float64 (745 GiB) over the same bytes
    src = zipfile.ZipFile(io.BytesIO(buf.getvalue()))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as dst:
        for info in src.infolist():
            data = src.read(info)
            if info.filename == "conn_w.npy":
                head = io.BytesIO()
                np.lib.format.write_array_header_1_0(
                    head, {"descr": "<f8", "fortran_order": False, "shape": (10**11,)})
                data = head.getvalue() + arrays["conn_w"].tobytes()
            dst.writestr(info.filename, data)
    path = tmp_path / "bomb.evb"
    path.write_bytes(out.getvalue())
    assert path.stat().st_size < 1_000_000

    def load():
        with pytest.raises(NetworkFileError, match="bomb.evb: array 'conn_w' declares"):
            load_networks(path)
    assert _peak(load) < 20_000_000


def test_many_maximal_networks_are_refused_before_their_dense_matrices(tmp_path):
    p, n = 10, 4096
    assert p * n * (n + 1) > MAX_DENSE_CELLS
    g = p * n
    arrays = _population_arrays([_net()])
    arrays.update(n_inputs=np.full(p, 150, dtype=np.int64), tau_max=np.full(p, 5),
                  n_neurons=np.full(p, n, dtype=np.int64),
                  outputs=np.tile(np.array([n - 2, n - 1]), (p, 1)),
                  types=np.zeros(g, np.int8), delays=np.zeros(g, np.int8),
                  birth=np.zeros(g, np.int32), has_bias=np.zeros(g, bool),
                  bias=np.zeros(g), conn_count=np.zeros(g, np.int64),
                  conn_src=np.zeros(0, np.int32), conn_w=np.zeros(0))
    path = tmp_path / "big.evb"
    with open(path, "wb") as f:
        np.savez(f, **arrays)

    def load():
        with pytest.raises(NetworkFileError, match="big.evb: networks too large in total"):
            load_networks(path)
    assert _peak(load) < 50_000_000


def test_deeply_nested_json_is_one_line(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text("[" * 200_000 + "]" * 200_000)
    with pytest.raises(NetworkFileError, match="deep.json: invalid JSON"):
        load_networks(path)


@pytest.mark.parametrize("field", ["delay", "birth"])
def test_huge_integers_in_json_are_refused(tmp_path, field):
    obj = network_to_json(_net())
    obj["neurons"][0][field] = 10**40
    path = tmp_path / "huge.json"
    path.write_text(json.dumps(obj))
    with pytest.raises(NetworkFileError,
                       match=rf"huge.json: neurons\[0\]\.{field}: integer 100…000 \(41 digits\) is "
                       "out of range"):
        load_networks(path)


def test_huge_integer_text_in_json_is_refused(tmp_path):
    path = tmp_path / "digits.json"
    path.write_text('{"format": "evbots-network", "version": ' + "9" * 5000 + "}")
    with pytest.raises(NetworkFileError,
                       match=r"digits.json: version: integer 999…999 \(5000 digits\)"):
        load_networks(path)


def test_saved_networks_still_load(tmp_path):
    path = tmp_path / "ok.evb"
    save_networks(path, [_net(), _net()])
    assert len(load_networks(path)) == 2
