"""Grids fitted to kinks (granulex.models.fv1d.segment_counts / fitted_nodes /
FV1DModel.fitted_to) and the pieces of an extrapolation that stop at their nodes
(granulex.solvers.richardson): the segments, the nesting of a family of grids, the
interpolated correction and the interpolation of a profile across a kink."""

import numpy as np
import pytest

from granulex.models.fv1d import MIN_SEGMENT, fitted_nodes, segment_counts
from granulex.models.fv_ops import cubic_interpolation
from granulex.solvers.richardson import extrapolate_array, upsample

H = 7.0


def test_segments_share_the_intervals_in_proportion_with_a_node_on_each_kink():
    breaks, counts = segment_counts(H, [5.9, 3.19, 3.25, 6.92], 64)
    assert breaks == (3.19, 3.25, 5.9, 6.92)  # sorted
    assert sum(counts) == 64 and min(counts) >= 1
    share = np.diff([0.0, *breaks, H]) / H * 64
    assert np.all(np.abs(np.array(counts) - share) < 1.0)


def test_a_kink_too_close_to_a_wall_or_to_another_kink_gets_no_node():
    h = H / 32
    gap = MIN_SEGMENT * h
    breaks, _ = segment_counts(H, [0.5 * gap, 2.0, 2.0 + 0.5 * gap, 4.0, H - 0.5 * gap], 32)
    assert breaks == (2.0, 4.0)
    assert segment_counts(H, [], 32) == ((), ())
    assert segment_counts(H, [0.1 * gap], 32) == ((), ())


def test_the_grids_of_a_family_nest_and_keep_their_nodes_on_the_kinks():
    breaks, counts = segment_counts(H, [0.3 * H, 0.3 * H + 0.04, 0.83 * H], 16)
    coarse = fitted_nodes(H, 16, breaks, counts)
    for k in (1, 2, 3):
        fine = fitted_nodes(H, 16 * 2**k, breaks, counts)
        assert np.array_equal(fine[:: 2**k], coarse)  # nested exactly: the common nodes coincide
        assert fine[0] == 0.0 and fine[-1] == H and np.all(np.diff(fine) > 0)
        for b in breaks:
            assert np.min(np.abs(fine - b)) == 0.0
    with pytest.raises(ValueError, match="multiples of 16"):
        fitted_nodes(H, 24, breaks, counts)


def _kinked(x, at=0.375):
    """Smooth on each side of ``at``, continuous, with a jump in slope there."""
    return np.where(x < at, np.sin(3 * x), np.sin(3 * at) + 2 * (x - at) + np.cos(5 * x) - np.cos(5 * at))


def test_the_correction_is_interpolated_on_each_side_of_a_kink_only():
    """A correction smooth on each side of a node on a kink, whose value there is the limit
    from the left (as ν takes the branch of its own discrete value): interpolated without
    crossing or using that node, its error falls ~16-fold per halving (fourth order); across
    it, it does not converge."""
    def error(n, breaks):
        x = np.linspace(0.0, 1.0, n + 1)
        xc = x[::2]
        k = int(np.argmin(np.abs(xc - 0.375)))
        assert xc[k] == 0.375  # a node of the coarse grid
        true = np.where(x < 0.375, np.cos(x), 1.0 + x ** 2)
        true[2 * k] = np.cos(0.375)  # the node's value: the left branch
        coarse_correction = true[::2]
        fine = np.zeros(n + 1)
        got = extrapolate_array(fine, fine[::2] - 3.0 * coarse_correction, breaks=(k,) if breaks else ())
        return float(np.max(np.abs(got - true)))

    fitted = [error(n, True) for n in (32, 64, 128)]
    assert 12 < fitted[0] / fitted[1] < 20 and 12 < fitted[1] / fitted[2] < 20, fitted
    across = [error(n, False) for n in (32, 64, 128)]
    assert min(across) > 100 * max(fitted)


def test_without_breaks_the_extrapolated_array_is_that_of_the_uniform_grid():
    rng = np.random.default_rng(3)
    fine, coarse = rng.standard_normal(33), rng.standard_normal(17)
    assert np.array_equal(extrapolate_array(fine, coarse), fine + upsample((fine[::2] - coarse) / 3.0))


def test_a_profile_is_interpolated_to_fourth_order_without_crossing_its_kink():
    at = 0.3771  # between the nodes of the uniform grids, a node of its own

    def error(n, breaks):
        nodes = np.sort(np.concatenate([np.linspace(0.0, 1.0, n + 1), [at]]))
        k = int(np.argmin(np.abs(nodes - at)))
        x = np.random.default_rng(0).uniform(0.0, 1.0, 500)
        f = _kinked(nodes, at)
        got = cubic_interpolation(x, nodes, f, [k] if breaks else [])
        assert np.array_equal(cubic_interpolation(nodes, nodes, f, [k]), f)  # exact at the nodes
        return float(np.max(np.abs(got - _kinked(x, at))))

    e = [error(n, True) for n in (16, 32, 64)]
    assert 12 < e[0] / e[1] < 20 and 12 < e[1] / e[2] < 20, e
    assert error(64, False) > 100 * e[-1]
