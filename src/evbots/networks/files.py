"""Network files: a compact binary population format and a JSON controller format.

Both are specified in ``docs/file-formats-networks.md``. In short:

* **Binary population** (any extension, ``.evnet`` by convention): a ZIP archive of NumPy
  ``.npy`` arrays, written deflate-compressed (``numpy.savez_compressed``; stored archives of
  ``numpy.savez`` read as well), loaded with ``allow_pickle=False``.
  ``magic`` (the bytes ``EVBOTS-NETPOP``) and ``version`` (1) come first; the networks are
  stored sparsely (CSR: per-neuron connection counts, sources, weights).
* **JSON controller** (``.json``): one network, one object per non-input neuron listing its
  incoming connections, for carrying a controller to a robot.

Loading checks everything (magic, version, keys, dtypes, shapes, index ranges, finite
values, and finally :meth:`Network.validate`) and raises :class:`NetworkFileError` with
one line naming the file and the fault. Writing is atomic (:func:`evbots.fileio.atomic_write`):
a file is never left half-written, and gets the usual permissions.
"""

from __future__ import annotations

import io
import json
import math
import os
import zipfile
import zlib
from collections.abc import Sequence
from typing import Any

import numpy as np

from evbots.fileio import FileRefused, FileTooLarge, atomic_write, open_regular, read_bounded
from evbots.limits import MAX_NETWORKS as _MAX_NETWORKS
from evbots.limits import MAX_NEURONS  # largest network a file may hold
from evbots.networks.genome import (
    INPUT,
    INPUT_TYPES,
    NEARNESS,
    TAU_MAX,
    UNIT_CODES,
    UNIT_NAMES,
    Network,
    NetworkError,
)
from evbots.numbers import NumberOutOfRange, loads_json

__all__ = [
    "MAX_NEURONS",
    "MAX_FILE_BYTES",
    "MAX_NETWORKS",
    "MAX_DENSE_CELLS",
    "MAGIC",
    "VERSION",
    "JSON_FORMAT",
    "NetworkFileError",
    "save_population",
    "load_population",
    "save_network_json",
    "load_network_json",
    "network_to_json",
    "network_from_json",
    "save_networks",
    "load_networks",
]

#: First array of a binary population file.
MAGIC = b"EVBOTS-NETPOP"
#: Version of both formats written by this module (the only one it reads).
VERSION = 1
#: Largest network file read (bytes); a population of 40 initial networks is ~3 MB.
MAX_FILE_BYTES = 256 * 1024 * 1024
#: Most networks one population file may hold (defined in :mod:`evbots.limits`, which the
#: command line reads without importing NumPy).
MAX_NETWORKS = _MAX_NETWORKS
#: Most weight-matrix cells (sum of N x (N + 1) over the networks) one file may ask for:
#: the loader builds each network's dense matrices (9 bytes a cell), so this bounds its
#: memory at about 1.2 GB whatever the file claims (docs/limits.md).
MAX_DENSE_CELLS = 2**27
#: ``format`` field of a JSON controller.
JSON_FORMAT = "evbots-network"

_BINARY_KEYS = {
    "magic": (np.uint8, 1),
    "version": (np.int64, 1),
    "n_inputs": (np.int64, 1),
    "tau_max": (np.int64, 1),
    "n_neurons": (np.int64, 1),
    "outputs": (np.int64, 2),
    "types": (np.int8, 1),
    "delays": (np.int8, 1),
    "birth": (np.int32, 1),
    "has_bias": (np.bool_, 1),
    "bias": (np.float64, 1),
    "conn_count": (np.int64, 1),
    "conn_src": (np.int32, 1),
    "conn_w": (np.float64, 1),
}


class NetworkFileError(NetworkError):
    """A network file cannot be read: the one-line message names the file and the fault."""

    def __init__(self, path: str | os.PathLike[str], fault: str) -> None:
        self.path = str(path)
        self.fault = fault
        super().__init__(f"{self.path}: {fault}")


# ---------------------------------------------------------------------- binary format
def _population_arrays(networks: Sequence[Network]) -> dict[str, np.ndarray]:
    conn_count, conn_src, conn_w = [], [], []
    for net in networks:
        conn = net.mask[:, :-1]
        rows, cols = np.divmod(np.flatnonzero(conn), conn.shape[1])  # row-major, as nonzero
        conn_count.append(conn.sum(axis=1))
        conn_src.append(cols)
        conn_w.append(net.weights[rows, cols])
    return {
        "magic": np.frombuffer(MAGIC, dtype=np.uint8),
        "version": np.array([VERSION], dtype=np.int64),
        "n_inputs": np.array([n.n_inputs for n in networks], dtype=np.int64),
        "tau_max": np.array([n.tau_max for n in networks], dtype=np.int64),
        "n_neurons": np.array([n.n_neurons for n in networks], dtype=np.int64),
        "outputs": np.array([n.outputs for n in networks], dtype=np.int64).reshape(-1, 2),
        "types": np.concatenate([n.types for n in networks]).astype(np.int8),
        "delays": np.concatenate([n.delays for n in networks]).astype(np.int8),
        "birth": np.concatenate([n.birth for n in networks]).astype(np.int32),
        "has_bias": np.concatenate([n.mask[:, -1] for n in networks]),
        "bias": np.concatenate([n.weights[:, -1] for n in networks]),
        "conn_count": np.concatenate(conn_count).astype(np.int64),
        "conn_src": np.concatenate(conn_src).astype(np.int32),
        "conn_w": np.concatenate(conn_w).astype(np.float64),
    }


def save_population(path: str | os.PathLike[str], networks: Sequence[Network]) -> None:
    """Write networks to a binary population file (atomically)."""
    if len(networks) == 0:
        raise NetworkError("cannot save an empty population")
    buf = io.BytesIO()
    # numeric arrays only; the keyword named, the checker sees none is called allow_pickle
    np.savez_compressed(buf, allow_pickle=False, **_population_arrays(networks))
    atomic_write(path, buf.getvalue())


def _read_bounded(path: str | os.PathLike[str]) -> bytes:
    """The file's bytes, refusing (before reading them all) one over MAX_FILE_BYTES."""
    try:
        return read_bounded(path, MAX_FILE_BYTES, "network file")
    except OSError as e:
        raise NetworkFileError(path, f"cannot read file ({e.strerror or e})") from None
    except FileTooLarge:
        raise NetworkFileError(path, f"larger than the {MAX_FILE_BYTES} bytes a network file "
                               "may have (docs/limits.md)") from None
    except FileRefused as e:  # a FIFO, a device, a socket
        raise NetworkFileError(path, str(e).removeprefix(f"{path}: ")) from None


def _check_member_sizes(path: str | os.PathLike[str], raw: bytes) -> None:
    """Refuse arrays whose headers ask for more memory than their stored bytes (numpy
    allocates the declared shape before reading), or archives that inflate beyond
    MAX_FILE_BYTES, before any array is loaded."""
    with zipfile.ZipFile(io.BytesIO(raw)) as zf:
        infos = zf.infolist()
        if sum(i.file_size for i in infos) > MAX_FILE_BYTES:
            raise NetworkFileError(path, f"its arrays hold more than {MAX_FILE_BYTES} bytes "
                                   "(docs/limits.md)")
        for info in infos:
            with zf.open(info) as f:
                version = np.lib.format.read_magic(f)
                if version == (1, 0):
                    shape, _, dtype = np.lib.format.read_array_header_1_0(f)
                else:
                    shape, _, dtype = np.lib.format.read_array_header_2_0(f)
            nbytes = math.prod(shape) * dtype.itemsize
            if nbytes > info.file_size:
                raise NetworkFileError(path, f"array '{info.filename.removesuffix('.npy')}' "
                                       f"declares {nbytes} bytes but stores {info.file_size}")


def _read_arrays(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    raw = _read_bounded(path)
    if not raw.startswith(b"PK"):
        raise NetworkFileError(path, "not an evbots binary network file (no ZIP header)")
    arrays: dict[str, np.ndarray] = {}
    try:
        _check_member_sizes(path, raw)
        with np.load(io.BytesIO(raw), allow_pickle=False) as z:
            names = set(z.files)
            missing = sorted(set(_BINARY_KEYS) - names)
            if "magic" in names and "version" in names:
                arrays["magic"] = z["magic"]
                arrays["version"] = z["version"]
                _check_header(path, arrays)
            if missing:
                raise NetworkFileError(path, f"missing arrays: {', '.join(missing)}")
            unknown = sorted(names - set(_BINARY_KEYS))
            if unknown:
                raise NetworkFileError(path, f"unknown arrays: {', '.join(unknown)}")
            for key in _BINARY_KEYS:
                arrays[key] = z[key]
    except NetworkFileError:
        raise
    except (zipfile.BadZipFile, EOFError, ValueError, OSError, KeyError, TypeError,
            NotImplementedError, RuntimeError, zlib.error) as e:
        raise NetworkFileError(
            path, f"truncated or corrupt file ({type(e).__name__}: {e})"
        ) from None
    return arrays


def _check_header(path: str | os.PathLike[str], a: dict[str, np.ndarray]) -> None:
    magic = a["magic"]
    if magic.dtype != np.uint8 or magic.tobytes() != MAGIC:
        raise NetworkFileError(path, "not an evbots binary network file (bad magic)")
    v = a["version"]
    if v.shape != (1,) or v.dtype.kind not in "iu":
        raise NetworkFileError(path, "malformed version field")
    if int(v[0]) != VERSION:
        raise NetworkFileError(
            path, f"unsupported format version {int(v[0])} (this evbots reads version {VERSION})"
        )


def _networks_from_arrays(path: str | os.PathLike[str], a: dict[str, np.ndarray]) -> list[Network]:
    for key, (dtype, ndim) in _BINARY_KEYS.items():
        if a[key].dtype != dtype or a[key].ndim != ndim:
            raise NetworkFileError(
                path,
                f"array '{key}' must be {np.dtype(dtype).name} with {ndim} dimension(s), "
                f"got {a[key].dtype.name} with shape {a[key].shape}",
            )
    P = a["n_inputs"].shape[0]
    if P == 0:
        raise NetworkFileError(path, "the file holds no networks")
    if P > MAX_NETWORKS:
        raise NetworkFileError(path, f"{P} networks, more than the {MAX_NETWORKS} a file may "
                               "hold (docs/limits.md)")
    for key in ("tau_max", "n_neurons"):
        if a[key].shape != (P,):
            raise NetworkFileError(path, f"array '{key}' must have shape ({P},)")
    if a["outputs"].shape != (P, 2):
        raise NetworkFileError(path, f"array 'outputs' must have shape ({P}, 2)")
    sizes = a["n_neurons"]
    if np.any(sizes < 1) or np.any(sizes > MAX_NEURONS):
        raise NetworkFileError(path, f"neuron counts out of range 1..{MAX_NEURONS}")
    cells = int((sizes * (sizes + 1)).sum())
    if cells > MAX_DENSE_CELLS:
        raise NetworkFileError(path, f"networks too large in total ({cells} weight cells, "
                               f"the limit is {MAX_DENSE_CELLS}, docs/limits.md)")
    G = int(sizes.sum())
    for key in ("types", "delays", "birth", "has_bias", "bias", "conn_count"):
        if a[key].shape != (G,):
            raise NetworkFileError(
                path, f"array '{key}' must have {G} entries (one per neuron), got {a[key].size}"
            )
    counts = a["conn_count"]
    if np.any(counts < 0):
        raise NetworkFileError(path, "negative connection counts")
    C = int(counts.sum())
    for key in ("conn_src", "conn_w"):
        if a[key].shape != (C,):
            raise NetworkFileError(
                path, f"array '{key}' must have {C} entries (one per connection), got {a[key].size}"
            )
    if not np.all(np.isfinite(a["conn_w"])) or not np.all(np.isfinite(a["bias"])):
        raise NetworkFileError(path, "non-finite weight (NaN or infinity)")
    nets = []
    g = c = 0
    for i in range(P):
        N = int(sizes[i])
        cnt = counts[g : g + N]
        n_conn = int(cnt.sum())
        src = a["conn_src"][c : c + n_conn].astype(np.int64)
        w = a["conn_w"][c : c + n_conn]
        if src.size and (src.min() < 0 or src.max() >= N):
            raise NetworkFileError(path, f"network {i}: connection source out of range 0..{N - 1}")
        rows = np.repeat(np.arange(N), cnt)
        if np.any((rows[1:] == rows[:-1]) & (src[1:] <= src[:-1])):
            raise NetworkFileError(
                path, f"network {i}: connection sources not strictly ascending per neuron"
            )
        mask = np.zeros((N, N + 1), dtype=bool)
        weights = np.zeros((N, N + 1))
        mask[rows, src] = True
        weights[rows, src] = w
        mask[:, N] = a["has_bias"][g : g + N]
        weights[:, N] = np.where(mask[:, N], a["bias"][g : g + N], 0.0)
        if np.any(a["bias"][g : g + N][~mask[:, N]] != 0.0):
            raise NetworkFileError(path, f"network {i}: bias value on a neuron without bias")
        try:
            nets.append(
                Network(
                    n_inputs=int(a["n_inputs"][i]),
                    types=a["types"][g : g + N],
                    delays=a["delays"][g : g + N],
                    outputs=a["outputs"][i],
                    birth=a["birth"][g : g + N],
                    weights=weights,
                    mask=mask,
                    tau_max=int(a["tau_max"][i]),
                )
            )
        except NetworkError as e:
            raise NetworkFileError(path, f"network {i}: {e}") from None
        g += N
        c += n_conn
    return nets


def load_population(path: str | os.PathLike[str]) -> list[Network]:
    """Read a binary population file; raise :class:`NetworkFileError` on any fault."""
    a = _read_arrays(path)
    return _networks_from_arrays(path, a)


# ---------------------------------------------------------------------- JSON format
def network_to_json(net: Network) -> dict[str, Any]:
    """The JSON controller object of one network (see the format document)."""
    N = net.n_neurons
    neurons = []
    for n in range(net.n_inputs, N):
        src = net.sources(n)
        neurons.append(
            {
                "id": n,
                "type": UNIT_NAMES[int(net.types[n])],
                "delay": int(net.delays[n]),
                "birth": int(net.birth[n]),
                "bias": float(net.weights[n, N]) if net.mask[n, N] else None,
                "inputs": [[int(j), float(net.weights[n, j])] for j in src],
            }
        )
    out = {
        "format": JSON_FORMAT,
        "version": VERSION,
        "n_inputs": net.n_inputs,
        "tau_max": net.tau_max,
        "outputs": net.outputs.tolist(),
        "neurons": neurons,
    }
    near = net.nearness_inputs()
    if near.size:  # written only when there are any: other files are as before
        out["nearness_inputs"] = near.tolist()
    return out


def _need(path: Any, obj: Any, key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if not isinstance(obj, dict) or key not in obj:
        raise NetworkFileError(path, f"{where}: missing field '{key}'")
    v = obj[key]
    if kind is int and (isinstance(v, bool) or not isinstance(v, int)):
        raise NetworkFileError(path, f"{where}: field '{key}' must be an integer")
    if kind is int and not -(2**31) < v < 2**31:
        raise NetworkFileError(path, f"{where}: field '{key}' out of range")
    if kind is not int and not isinstance(v, kind):
        raise NetworkFileError(path, f"{where}: field '{key}' has the wrong type")
    return v


def _number(path: Any, v: Any, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise NetworkFileError(path, f"{where}: weight must be a number")
    if not math.isfinite(v):
        raise NetworkFileError(path, f"{where}: non-finite weight (NaN or infinity)")
    return float(v)


_TOP_KEYS = {"format", "version", "n_inputs", "tau_max", "outputs", "neurons",
             "nearness_inputs"}
_NEURON_KEYS = {"id", "type", "delay", "birth", "bias", "inputs"}


def network_from_json(obj: Any, path: str | os.PathLike[str] = "<json>") -> Network:
    """Build a network from a JSON controller object; strict (unknown keys are errors)."""
    if not isinstance(obj, dict):
        raise NetworkFileError(path, "the JSON document must be an object")
    if obj.get("format") != JSON_FORMAT:
        raise NetworkFileError(path, f"not an evbots network (format must be '{JSON_FORMAT}')")
    version = _need(path, obj, "version", int, "top level")
    if version != VERSION:
        raise NetworkFileError(
            path, f"unsupported format version {version} (this evbots reads version {VERSION})"
        )
    unknown = sorted(set(obj) - _TOP_KEYS)
    if unknown:
        raise NetworkFileError(path, f"top level: unknown fields {unknown}")
    L = _need(path, obj, "n_inputs", int, "top level")
    tau_max = obj.get("tau_max", TAU_MAX)
    if isinstance(tau_max, bool) or not isinstance(tau_max, int) or not 0 <= tau_max <= 127:
        raise NetworkFileError(path, "top level: field 'tau_max' must be an integer 0..127")
    outputs = _need(path, obj, "outputs", list, "top level")
    neurons = _need(path, obj, "neurons", list, "top level")
    N = L + len(neurons)
    if L < 1 or N > MAX_NEURONS:
        raise NetworkFileError(path, f"top level: need 1 <= n_inputs and N <= {MAX_NEURONS}")
    types = np.full(N, INPUT, dtype=np.int8)
    near = obj.get("nearness_inputs", [])
    if not isinstance(near, list) or any(
            isinstance(j, bool) or not isinstance(j, int) or not 0 <= j < L for j in near):
        raise NetworkFileError(path, f"top level: field 'nearness_inputs' must be a list of "
                               f"input indices 0..{L - 1}")
    types[near] = NEARNESS
    delays = np.zeros(N, dtype=np.int64)
    birth = np.zeros(N, dtype=np.int64)
    mask = np.zeros((N, N + 1), dtype=bool)
    weights = np.zeros((N, N + 1))
    for k, nd in enumerate(neurons):
        n = L + k
        where = f"neuron {n}"
        if not isinstance(nd, dict):
            raise NetworkFileError(path, f"{where}: must be an object")
        extra = sorted(set(nd) - _NEURON_KEYS)
        if extra:
            raise NetworkFileError(path, f"{where}: unknown fields {extra}")
        if _need(path, nd, "id", int, where) != n:
            raise NetworkFileError(path, f"{where}: 'id' must be {n} (neurons in update order)")
        name = _need(path, nd, "type", str, where)
        if name not in UNIT_CODES or UNIT_CODES[name] in INPUT_TYPES:
            raise NetworkFileError(path, f"{where}: unknown unit type '{name}'")
        types[n] = UNIT_CODES[name]
        delays[n] = _need(path, nd, "delay", int, where)
        birth[n] = _need(path, nd, "birth", int, where)
        if "bias" not in nd:
            raise NetworkFileError(path, f"{where}: missing field 'bias' (null for none)")
        if nd["bias"] is not None:
            mask[n, N] = True
            weights[n, N] = _number(path, nd["bias"], where)
        for item in _need(path, nd, "inputs", list, where):
            if not (isinstance(item, list) and len(item) == 2):
                raise NetworkFileError(path, f"{where}: each input must be [source, weight]")
            j = item[0]
            if isinstance(j, bool) or not isinstance(j, int) or not 0 <= j < N:
                raise NetworkFileError(path, f"{where}: input source {j!r} out of range 0..{N - 1}")
            if mask[n, j]:
                raise NetworkFileError(path, f"{where}: duplicate input from neuron {j}")
            mask[n, j] = True
            weights[n, j] = _number(path, item[1], where)
    if not all(isinstance(o, int) and not isinstance(o, bool) and 0 <= o < N for o in outputs):
        raise NetworkFileError(path, f"top level: outputs must be neuron indices 0..{N - 1}")
    if np.any(np.abs(delays) > 127):
        raise NetworkFileError(path, "delay out of range")
    if np.any(np.abs(birth) >= 2**31):
        raise NetworkFileError(path, "birth generation out of range")
    try:
        return Network(
            n_inputs=L,
            types=types,
            delays=delays,
            outputs=np.array(outputs, dtype=np.int64),
            birth=birth,
            weights=weights,
            mask=mask,
            tau_max=tau_max,
        )
    except NetworkError as e:
        raise NetworkFileError(path, str(e)) from None


def save_network_json(path: str | os.PathLike[str], net: Network) -> None:
    """Write one network as a JSON controller (atomically; floats round-trip exactly)."""
    text = json.dumps(network_to_json(net), indent=1, allow_nan=False)
    atomic_write(path, (text + "\n").encode())


def load_network_json(path: str | os.PathLike[str]) -> Network:
    """Read a JSON controller; raise :class:`NetworkFileError` on any fault."""
    try:
        text = _read_bounded(path).decode("utf-8-sig")
    except UnicodeDecodeError:
        raise NetworkFileError(path, "not a JSON network (not UTF-8 text)") from None
    try:
        obj = loads_json(text, str(path))
    except NumberOutOfRange as e:
        raise NetworkFileError(path, e.detail) from None
    except json.JSONDecodeError as e:
        raise NetworkFileError(path, f"invalid JSON at line {e.lineno}: {e.msg}") from None
    except RecursionError:
        raise NetworkFileError(path, "invalid JSON (nested too deeply)") from None
    except ValueError as e:  # e.g. an integer of more than 4300 digits
        raise NetworkFileError(path, f"invalid JSON ({e})") from None
    return network_from_json(obj, path)


# ---------------------------------------------------------------------- either format
def load_networks(path: str | os.PathLike[str]) -> list[Network]:
    """Read a binary population or a JSON controller, told apart by content."""
    try:
        with open_regular(path, "network file") as f:
            head = f.read(64).removeprefix(b"\xef\xbb\xbf").lstrip()
    except OSError as e:
        raise NetworkFileError(path, f"cannot read file ({e.strerror or e})") from None
    except FileRefused as e:  # a FIFO, a device, a socket
        raise NetworkFileError(path, str(e).removeprefix(f"{path}: ")) from None
    if head[:1] in (b"{", b"["):
        return [load_network_json(path)]
    if head.startswith(b"PK"):
        return load_population(path)
    raise NetworkFileError(path, "not an evbots network file (neither ZIP nor JSON)")


def save_networks(path: str | os.PathLike[str], networks: Sequence[Network]) -> None:
    """Write JSON if ``path`` ends in ``.json`` (exactly one network), else binary."""
    if str(path).lower().endswith(".json"):
        if len(networks) != 1:
            raise NetworkError("a JSON controller file holds exactly one network")
        save_network_json(path, networks[0])
    else:
        save_population(path, networks)
