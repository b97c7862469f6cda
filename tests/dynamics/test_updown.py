"""Up/down sweeps: the hardening Duffing oscillator jumps at its folds; figures are written."""
import numpy as np

from planetherm.dynamics.branch_plots import plot_branches, plot_up_down
from planetherm.dynamics.continuation import continue_orbits
from planetherm.dynamics.oscillators import DuffingFactory
from planetherm.dynamics.updown import up_down_sweep

from test_continuation import DUFFING, harmonic_balance_folds


def test_duffing_up_and_down_sweeps_jump_at_the_folds(tmp_path):
    factory = DuffingFactory("omega", **DUFFING)
    # grid step 0.007 whose nodes stay ≥ 0.002 away from the folds (critical slowing down there)
    values = 0.951 + 0.007 * np.arange(36)
    res = up_down_sweep(factory, values, executor="serial", n_transient=400, n_record=32,
                        lyapunov=None, checkpoint_dir=str(tmp_path / "ck"))
    assert len(res.intervals) == 1
    iv = res.intervals[0]
    lo, hi = harmonic_balance_folds(DUFFING["zeta"], DUFFING["gamma"], DUFFING["force"])
    # the down sweep jumps up between outer[0] and inner[0] (the lower fold), the up sweep jumps
    # down between inner[1] and outer[1] (the upper fold): one grid step each
    assert iv.outer[0] < lo < iv.inner[0]
    assert iv.inner[1] < hi < iv.outer[1]
    assert np.isclose(iv.outer[1] - iv.inner[1], 0.007) and np.isclose(iv.inner[0] - iv.outer[0], 0.007)
    # inside, the up sweep rides the continuation's upper stable branch, the down sweep the
    # lower one (nearest of the two branch states interpolated at the same Ω)
    branch = continue_orbits(factory, 0.95, [0.0, 0.0], stop=(0.95, 1.2), n_settle=300)
    i1, i2 = sorted(f.index for f in branch.special_points("fold"))

    def on_branch(sl, om):
        v, Y = branch.values[sl], branch.states[sl]
        order = np.argsort(v)
        return np.array([np.interp(om, v[order], Y[order, j]) for j in range(Y.shape[1])])

    for k in np.nonzero(inside := (values >= iv.inner[0]) & (values <= iv.inner[1]))[0]:
        upper = on_branch(slice(0, i1 + 1), values[k])
        lower = on_branch(slice(i2 + 1, None), values[k])
        y_up, y_down = res.up.strobe[k, -1], res.down.strobe[k, -1]
        assert np.linalg.norm(y_up - upper) < 0.2 * np.linalg.norm(y_up - lower)
        assert np.linalg.norm(y_down - lower) < 0.2 * np.linalg.norm(y_down - upper)
    assert inside.sum() == 5
    # resumable: a second call loads every point from the checkpoints
    again = up_down_sweep(factory, values, executor="serial", n_transient=400, n_record=32,
                          lyapunov=None, checkpoint_dir=str(tmp_path / "ck"))
    assert again.up.computed == [] and again.down.computed == []
    np.testing.assert_array_equal(again.disagree, res.disagree)
    assert "1.063" in res.table()
    plot_up_down(res, path=tmp_path / "updown.png")
    plot_branches(branch, [res.up, res.down], path=tmp_path / "branch.png")
    plot_branches(branch, measure="amplitude", path=tmp_path / "amplitude.png")
    res.save(tmp_path)
    for name in ("updown.png", "branch.png", "amplitude.png", "updown_hysteresis.json"):
        assert (tmp_path / name).stat().st_size > 0


def test_executor_names_read_from_a_command_line_are_compared_by_value():
    """An executor name from argparse or a case file is a new string object, not the interned
    literal: "process" (both sweeps in two worker processes) must still run and give the serial
    sweeps' points bit for bit (the same compiled integration in another process)."""
    factory = DuffingFactory("omega", **DUFFING)
    values = 1.05 + 0.01 * np.arange(3)
    serial = up_down_sweep(factory, values, executor="".join(("ser", "ial")), n_transient=200, n_record=8,
                           lyapunov=None)
    process = up_down_sweep(factory, values, executor="".join(("pro", "cess")), n_transient=200, n_record=8,
                            lyapunov=None)
    for a, b in ((serial.up, process.up), (serial.down, process.down)):
        np.testing.assert_array_equal(a.strobe, b.strobe)
    # the two directions meet different branches here (inside the hysteresis loop)
    assert not np.array_equal(serial.up.strobe, serial.down.strobe)
