"""Checkpoints and population snapshots of a run (docs/evolution.md, docs/limits.md).

After every generation g the run writes ``checkpoint.bin``: everything needed to play
generation g + 1 exactly as an uninterrupted run would (the bred population, the elite
kept for n-elitism, the world-schedule state, the next individual id). Random generators
need no saved state: every generation's generators are derived from the run seed
(:mod:`evbots.evolution.seeds`); the checkpoint records the derivation scheme.

Writes are atomic (:func:`evbots.fileio.atomic_write`, the one atomic write of evbots): a
temporary file in the same directory, flushed and fsync'ed, then ``os.replace`` and an
fsync of the directory; a killed run leaves either the old or the new file, never half.

``checkpoint.bin`` layout (little-endian)::

    magic    12 bytes  b"EVBOTS-CKPT\\0"
    version  u32       2
    n_json   u64       length of the JSON header
    json     n_json    UTF-8 JSON: generation, next_id, world state, population and
                       elite bookkeeping, rng scheme, config_sha256 (the run's identity,
                       :func:`config_identity`); with ``optimizer = "es"`` also ``es``:
                       t and θ, m, v as base64 of little-endian float64 (a key present
                       only in es runs, so other checkpoints are as before)
    n_blob   u64       length of the genome blob
    blob     n_blob    u32 count, then per genome (population, then elite, then the hall
                       of fame's n_hall, a header key present only when a hall is
                       kept) u64 length and GenomeOps.pack(genome)
    sha256   32 bytes  of everything before it

**Identity.** A checkpoint names the run it belongs to: ``config_sha256`` is the SHA-256
of the run's configuration without ``generations`` (the one field ``resume --generations``
may change), and ``generation`` the generation it continues from. ``resume`` refuses a
checkpoint whose hash is not its run's (one copied from another run) and one older than
the run's database unless told to discard the later rows (docs/evolution.md). Checkpoints
written before the identity existed have no ``config_sha256`` and are accepted as they are.

Packing is cached by genome object (:class:`GenomePacker`): the survivors and the elite
are the same immutable objects from one generation to the next, so only the new
offspring are encoded each generation.

Snapshots ``populations/gen_GGGG.bin`` hold the population *as evaluated* in generation
GGGG (every ``snapshot_interval`` generations, at least every 50, and generation 0) in the
genome serialisation of :class:`~evbots.evolution.genomes.GenomeOps`; the matching
per-individual fitnesses are in ``run.sqlite``.
"""

from __future__ import annotations

import base64
import hashlib
import json
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evbots.evolution.es import ESState
from evbots.evolution.ga import Population
from evbots.evolution.genomes import GenomeFormatError, GenomeOps
from evbots.evolution.incremental import WorldState
from evbots.fileio import (
    NotRegularFile,
    atomic_write,
    check_free_space,
    open_regular,
)

__all__ = ["CheckpointError", "EvolutionState", "write_checkpoint", "read_checkpoint",
           "snapshot_path", "config_identity", "CHECKPOINT_NAME", "RNG_SCHEME",
           "checkpoint_bytes", "next_checkpoint_bytes"]

CHECKPOINT_NAME = "checkpoint.bin"
_MAGIC = b"EVBOTS-CKPT\x00"
_VERSION = 2
RNG_SCHEME = "SeedSequence([seed, purpose, *keys]) per generation (evbots.evolution.seeds)"


class CheckpointError(ValueError):
    """A checkpoint is missing, truncated, corrupt or of an unknown version."""


@dataclass(frozen=True, eq=False)
class EvolutionState:
    """What a run needs to play its next generation.

    Attributes:
        generation: the next generation to play (0 before the first).
        population: that generation's population.
        elite: the fittest of the generation before (n-elitism), None before generation 1.
        world: the world-schedule state.
        next_id: the next unused individual id.
        hall: the hall of fame's genomes, oldest first (``hall_of_fame.size``; empty
            without one).
        es: the evolution strategy's state (``optimizer = "es"``; None with the GA).
    """

    generation: int
    population: Population
    elite: Population | None
    world: WorldState
    next_id: int
    hall: tuple[Any, ...] = ()
    es: ESState | None = None


class GenomePacker:
    """``ops.pack`` with a cache of the genomes of the last call (immutable objects)."""

    def __init__(self, ops: GenomeOps) -> None:
        self.ops = ops
        self._cache: dict[int, tuple[Any, bytes]] = {}

    def pack_all(self, genomes: list[Any]) -> bytes:
        cache: dict[int, tuple[Any, bytes]] = {}
        parts = [struct.pack("<I", len(genomes))]
        for g in genomes:
            hit = self._cache.get(id(g)) or cache.get(id(g))
            data = hit[1] if hit is not None and hit[0] is g else self.ops.pack(g)
            cache[id(g)] = (g, data)
            parts.append(struct.pack("<Q", len(data)))
            parts.append(data)
        self._cache = cache
        return b"".join(parts)


def _unpack_all(ops: GenomeOps, blob: bytes) -> list[Any]:
    (count,) = struct.unpack_from("<I", blob, 0)
    pos, out = 4, []
    for _ in range(count):
        (n,) = struct.unpack_from("<Q", blob, pos)
        pos += 8
        if pos + n > len(blob):
            raise ValueError("genome blob truncated")
        out.append(ops.unpack(blob[pos:pos + n]))
        pos += n
    if pos != len(blob):
        raise ValueError("trailing bytes after the genomes")
    return out


#: Config fields added after checkpoints carried an identity, each with the value that does
#: what evbots did before the field existed. At that value a field is left out of the
#: identity, so a run saved before the field existed still resumes; any other value
#: (a run using the option) is part of it. A field added later goes here too.
IDENTITY_NEUTRAL: dict[str, dict[str, Any]] = {
    "mutation": {"weight_reading": "per_weight", "protect_inactive": False,
                 "activity_threshold": 0.01},
    "fitness": {"ties": "random", "win_speed": 0.0, "win_blocked": 0.0,
                "displacement": "farthest"},
    "hall_of_fame": {"size": 0, "interval": 10, "tournaments": 1},
}


def config_identity(config: Any) -> str:
    """The run identity a checkpoint carries: SHA-256 of the configuration's canonical JSON
    without ``generations`` (``resume --generations N`` changes only that) and without the
    fields of :data:`IDENTITY_NEUTRAL` at their neutral values."""
    data = {k: v for k, v in config.to_json().items() if k != "generations"}
    for section, neutral in IDENTITY_NEUTRAL.items():
        data[section] = {k: v for k, v in data[section].items()
                         if not (k in neutral and v == neutral[k])}
        if not data[section]:  # a section added later, all at its neutral values
            del data[section]
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()


def encode_checkpoint(state: EvolutionState, ops: GenomeOps,
                      packer: GenomePacker | None = None, identity: str | None = None
                      ) -> bytes:
    elite = state.elite
    header: dict[str, Any] = {
        "config_sha256": identity,
        "generation": state.generation,
        "next_id": state.next_id,
        "world": state.world.to_json(),
        "population": state.population.meta(),
        "n_population": len(state.population),
        "elite": None if elite is None else elite.meta(),
        "rng": RNG_SCHEME,
    }
    if state.hall:  # left out without a hall, so such checkpoints are as before
        header["n_hall"] = len(state.hall)
    if state.es is not None:  # left out with the GA, so such checkpoints are as before
        header["es"] = _es_json(state.es)
    genomes = (list(state.population.genomes) + ([] if elite is None else list(elite.genomes))
               + list(state.hall))
    js = json.dumps(header, sort_keys=True).encode()
    blob = (packer or GenomePacker(ops)).pack_all(genomes)
    body = b"".join((_MAGIC, struct.pack("<IQ", _VERSION, len(js)), js,
                     struct.pack("<Q", len(blob)), blob))
    return body + hashlib.sha256(body).digest()


def _vector_text(a: np.ndarray) -> str:
    return base64.b64encode(np.asarray(a, dtype="<f8").tobytes()).decode("ascii")


def _vector(text: str, n: int) -> np.ndarray:
    data = base64.b64decode(text.encode("ascii"), validate=True)
    if len(data) != 8 * n:
        raise ValueError(f"es vector of {len(data)} bytes, expected {8 * n}")
    return np.frombuffer(data, dtype="<f8").astype(np.float64)


def _es_json(es: ESState) -> dict[str, Any]:
    return {"t": es.t, "n": int(es.theta.shape[0]), "theta": _vector_text(es.theta),
            "m": _vector_text(es.m), "v": _vector_text(es.v)}


def _es_state(data: dict[str, Any] | None) -> ESState | None:
    if data is None:
        return None
    n = int(data["n"])
    return ESState(theta=_vector(data["theta"], n), m=_vector(data["m"], n),
                   v=_vector(data["v"], n), t=int(data["t"]))


def decode_checkpoint(data: bytes, ops: GenomeOps, source: str = "checkpoint",
                      identity: str | None = None) -> EvolutionState:
    """Decode a checkpoint; with ``identity``, refuse one written by another run."""

    def bad(why: str) -> CheckpointError:
        return CheckpointError(f"{source}: corrupt checkpoint ({why})")

    if len(data) < len(_MAGIC) + 12 + 8 + 32 or not data.startswith(_MAGIC):
        raise bad("not an evbots checkpoint or truncated")
    body, digest = data[:-32], data[-32:]
    if hashlib.sha256(body).digest() != digest:
        raise bad("checksum mismatch")
    version, n_json = struct.unpack_from("<IQ", body, len(_MAGIC))
    if version != _VERSION:
        raise CheckpointError(f"{source}: checkpoint version {version}, expected {_VERSION}")
    pos = len(_MAGIC) + 12
    try:
        header = json.loads(body[pos:pos + n_json])
        theirs = header.get("config_sha256")
        if identity is not None and theirs is not None and theirs != identity:
            raise CheckpointError(
                f"{source}: the checkpoint belongs to another run (its configuration hash "
                f"{theirs[:12]} is not this run's {identity[:12]}); refusing to resume from "
                "it")
        pos += n_json
        (n_blob,) = struct.unpack_from("<Q", body, pos)
        pos += 8
        if pos + n_blob != len(body):
            raise bad("length mismatch")
        genomes = _unpack_all(ops, body[pos:pos + n_blob])
        n = int(header["n_population"])
        n_hall = int(header.get("n_hall", 0))
        if not 0 <= n_hall <= len(genomes) - n:
            raise bad(f"n_hall {n_hall} for {len(genomes)} genomes")
        cut = len(genomes) - n_hall
        population = Population.from_meta(genomes[:n], header["population"])
        elite = (None if header["elite"] is None
                 else Population.from_meta(genomes[n:cut], header["elite"]))
        return EvolutionState(generation=int(header["generation"]), population=population,
                              elite=elite, world=WorldState.from_json(header["world"]),
                              next_id=int(header["next_id"]), hall=tuple(genomes[cut:]),
                              es=_es_state(header.get("es")))
    except CheckpointError:
        raise
    except (GenomeFormatError, KeyError, TypeError, ValueError, struct.error) as exc:
        # (a bad base64 es vector is a binascii.Error, a ValueError)
        raise bad(str(exc)) from None


def write_checkpoint(run_dir: Path, state: EvolutionState, ops: GenomeOps,
                     packer: GenomePacker | None = None, identity: str | None = None) -> int:
    """Write ``checkpoint.bin`` (atomically), carrying the run's ``identity``; its size in
    bytes. Refused before the write if the folder has not room for it
    (:class:`evbots.fileio.NotEnoughSpace`; the previous checkpoint stays)."""
    data = encode_checkpoint(state, ops, packer, identity)
    path = Path(run_dir) / CHECKPOINT_NAME
    check_free_space(path, len(data), CHECKPOINT_NAME)
    atomic_write(path, data)
    return len(data)


#: Bytes of a checkpoint's header and, per individual, its bookkeeping (JSON) and length.
_HEADER_BYTES, _PER_GENOME_BYTES = 4096, 96


def checkpoint_bytes(ops: GenomeOps, genome: Any, population_size: int) -> int:
    """About how many bytes a checkpoint of ``population_size`` genomes like ``genome``
    (plus the one elite) takes: population size x genome bytes, plus the header."""
    return _HEADER_BYTES + (population_size + 1) * (_PER_GENOME_BYTES + len(ops.pack(genome)))


def next_checkpoint_bytes(run_dir: Path, ops: GenomeOps, genome: Any,
                          population_size: int) -> int:
    """About how many bytes a run's next checkpoint needs: the size of its last one (an
    atomic write holds the old file and the new one at once), or
    :func:`checkpoint_bytes` before it has one."""
    path = Path(run_dir) / CHECKPOINT_NAME
    try:
        return path.stat().st_size
    except OSError:
        return checkpoint_bytes(ops, genome, population_size)


def read_checkpoint(run_dir: Path, ops: GenomeOps, identity: str | None = None
                    ) -> EvolutionState | None:
    """The run's checkpoint, or None if it has none yet; with ``identity`` (see
    :func:`config_identity`) a checkpoint of another run is a :class:`CheckpointError`."""
    path = Path(run_dir) / CHECKPOINT_NAME
    if not path.exists():
        return None
    try:
        with open_regular(path, "checkpoint") as f:  # a FIFO is refused, not waited on
            data = f.read()
    except NotRegularFile as exc:
        raise CheckpointError(str(exc)) from None
    except OSError as exc:
        raise CheckpointError(f"{path}: cannot read ({exc.strerror or exc})") from None
    return decode_checkpoint(data, ops, source=str(path), identity=identity)


def snapshot_path(run_dir: Path, generation: int) -> Path:
    return Path(run_dir) / "populations" / f"gen_{generation:04d}.bin"
