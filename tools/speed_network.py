"""The network update alone (docs/speed.md): ``step_network`` on history blocks of 4 and
8 robots of 40 initial Table 5.2 networks, each block stepped 200 times in a compiled
loop, one thread; microseconds per block-step (minimum and median of 7 rounds) and the
SHA-256 of every step's outputs and the final histories, to compare versions
(``python tools/speed_network.py``, with ``PYTHONPATH=src``; ``... speed_network.py fast``:
the fast precision's twin, float32 histories, docs/speed.md, "Fast precision";
``... speed_network.py parts``: where a block-step goes, the same measure on networks
without connections, with feedforward connections only, and with 120 internal neurons and
no connections, beside Table 5.2's)."""

import hashlib
import sys
import time

import numba
import numpy as np

from evbots._numba import fast
from evbots.networks.compiled import EMPTY, step_network
from evbots.networks.initial import initial_network
from evbots.networks.lane_ir import LANES
from evbots.networks.packed import new_history, pack_population

NETS, STEPS, ROUNDS = 40, 200, 7


def loop(step):
    """The compiled loop over steps and blocks, calling ``step`` (a ``step_network``)."""

    @numba.njit(cache=False)
    def run(args, n_inputs, lanes, inputs, history, outputs, out_log):
        (neuron_ptr, types, delays, bias, conn_ptr, conn_split, conn_src, conn_w,
         out_idx) = args
        for t in range(out_log.shape[0]):
            for b in range(history.shape[0]):
                step(neuron_ptr, types, delays, bias, conn_ptr, conn_split, conn_src,
                     conn_w, out_idx, n_inputs, b, lanes[b], b, inputs[t], history, outputs)
            out_log[t] = outputs

    return run


#: The networks of ``parts``: initial_network keywords by name.
PARTS = {"Table 5.2": {}, "no connections": {"feedforward_p": 0.0, "feedback_p": 0.0},
         "feedforward only": {"feedback_p": 0.0},
         "120 internal, no connections": {"n_internal": 120, "feedforward_p": 0.0,
                                          "feedback_p": 0.0}}


def measure(width: int, precision: str = "exact", **kw) -> tuple[float, float, str]:
    rng = np.random.default_rng(0)
    nets = [initial_network(rng, **kw) for _ in range(NETS)]
    packed = pack_population(nets)
    kargs = packed.kernel_args(precision)
    run = loop(step_network if precision == "exact" else fast(step_network))
    n_inputs = kargs[9]
    robot_net = np.repeat(np.arange(NETS, dtype=np.int64), width)
    R = robot_net.size
    lanes = np.full((NETS, LANES), EMPTY, dtype=np.int64)
    lanes[:, :width] = np.arange(R).reshape(NETS, width)
    inputs = rng.uniform(0.05, 1.0, size=(STEPS, R, n_inputs))
    times, digest = [], None
    for _ in range(ROUNDS):
        history = new_history(packed, robot_net)
        if precision != "exact":
            history = history.astype(np.float32)
        outputs = np.zeros((R, 2))
        log = np.zeros((STEPS, R, 2))
        c0 = time.process_time()
        run(kargs[:9], n_inputs, lanes, inputs, history, outputs, log)
        times.append(time.process_time() - c0)
        d = hashlib.sha256(log.tobytes())
        d.update(history.tobytes())
        digest = d.hexdigest()[:16]
    per = 1e6 / (STEPS * NETS)
    times = times[1:]  # the first round compiles
    return min(times) * per, float(np.median(times)) * per, digest


if __name__ == "__main__":
    numba.set_num_threads(1)
    if sys.argv[1:] == ["parts"]:
        for name, kw in PARTS.items():
            for w in (4, 8):
                lo, med, _ = measure(w, **kw)
                print(f"{name}: {w}-lane block-step {lo:.2f} us (minimum of {ROUNDS - 1}, "
                      f"median {med:.2f})")
        sys.exit(0)
    for w in (4, 8):
        lo, med, dig = measure(w, sys.argv[1] if len(sys.argv) > 1 else "exact")
        print(f"{w}-lane block-step {lo:.2f} us (minimum of {ROUNDS - 1}, median {med:.2f});"
              f" sha256 {dig}")
