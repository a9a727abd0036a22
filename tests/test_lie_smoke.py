import numpy as np
import pytest

import mrkit


def test_so3_exp_batch_matches_single():
    w = np.random.default_rng(0).normal(size=(5, 3))
    batch = mrkit.so3.exp(w)
    assert batch.shape == (5, 3, 3)
    for i in range(5):
        np.testing.assert_allclose(batch[i], mrkit.so3.exp(w[i]), rtol=0, atol=0)


def test_bad_shape_names_argument():
    with pytest.raises(ValueError, match="omega: expected"):
        mrkit.so3.exp([1.0, 2.0])
