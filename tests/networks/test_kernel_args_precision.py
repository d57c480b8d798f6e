"""The packed networks' kernel arguments in each precision (docs/speed.md, "Fast precision"):
exact hands over the packed arrays themselves, fast the biases and weights as float32."""

import numpy as np
import pytest

from evbots.networks.initial import initial_network
from evbots.networks.packed import pack_population, precision_dtypes


def _packed():
    return pack_population([initial_network(np.random.default_rng(s)) for s in (1, 2)])


def test_exact_arguments_are_the_packed_arrays_themselves():
    packed = _packed()
    assert all(a is b for a, b in zip(packed.kernel_args("exact"), packed.kernel_args(),
                                      strict=True))
    assert packed.kernel_args()[3].dtype == np.float64


def test_fast_arguments_round_biases_and_weights_to_float32_and_keep_the_rest():
    packed = _packed()
    exact, fast = packed.kernel_args(), packed.kernel_args("fast")
    assert len(fast) == len(exact)
    for i, (e, f) in enumerate(zip(exact, fast, strict=True)):
        if i in (3, 7):  # bias, conn_w
            assert f.dtype == np.float32
            np.testing.assert_array_equal(f, e.astype(np.float32))
        else:
            assert f is e


def test_precision_dtypes_name_the_two_precisions_and_refuse_others():
    assert precision_dtypes("exact") == (np.float64, np.float64)
    assert precision_dtypes("fast") == (np.float32, np.float32)
    with pytest.raises(ValueError, match="precision must be 'exact' or 'fast'"):
        precision_dtypes("half")
