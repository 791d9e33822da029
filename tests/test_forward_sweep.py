"""The shared forward sweep (_kernels/sweep.py) and the named scratch columns of the algorithms consuming it."""

from kinedyn._kernels import abi, load


def test_scratch_columns_fit_the_abi_widths():
    """Each algorithm's named scratch columns end exactly at the scratch width the abi allocates for it."""
    ne, cb, ab, acc, reg = (load(m) for m in ("newton_euler", "composite_body", "articulated_body", "acceleration",
                                              "regressor"))
    assert (ne.S_COL, ne.F_COL + 6) == (0, abi.RNEA_WIDTH)
    assert ne.H_COL + 3 == abi.GRAVITY_WIDTH and ne.M_COL == ne.S_COL + 6
    assert (cb.S_COL, cb.I_COL + 10) == (0, abi.CRBA_WIDTH)
    assert (cb.SDOT_COL, cb.CI_COL, cb.B_COL, cb.B_COL + 12) == (6, 12, 22, abi.CORIOLIS_WIDTH)
    assert (ab.C_COL, ab.IA_COL, ab.PA_COL, ab.U_COL, ab.D_COL) == (6, 12, 12 + 36, 48 + 6, 54 + 6)
    assert ab.TORQUE_COL + 1 == abi.ABA_WIDTH
    assert acc.SDOT_COL + 6 == abi.ACCELERATION_WIDTH
    assert (reg.R_COL, reg.O_COL, reg.W_COL, reg.ALPHA_COL, reg.A_COL + 3) == (6, 15, 18, 21, reg.WIDTH)

