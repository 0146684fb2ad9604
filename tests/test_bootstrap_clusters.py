"""The cluster bootstrap of Table 2's MAPE interval: flights of one condition move together."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from sim.analysis import stats as st


def _clustered(n_clusters: int, per: int, between: float, within: float, seed: int):
    """Percentage errors with a shared offset per cluster (a condition's wind, route, battery)."""
    rng = np.random.default_rng(seed)
    offset = rng.normal(0.0, between, n_clusters)
    err = np.repeat(offset, per) + rng.normal(0.0, within, n_clusters * per)
    real = 50.0 + rng.normal(0.0, 3.0, err.size)
    return real, real * (1.0 + err / 100.0), np.repeat(np.arange(n_clusters), per)


def test_one_row_per_cluster_is_the_iid_bootstrap() -> None:
    real, pred, _ = _clustered(30, 1, 0.0, 4.0, 1)
    iid = st.bootstrap_ci((real, pred), st.mape, n_boot=300, seed=5)
    clu = st.bootstrap_ci((real, pred), st.mape, n_boot=300, seed=5, groups=np.arange(30))
    assert clu == iid


def test_cluster_interval_is_wider_for_clustered_errors_and_keeps_its_coverage() -> None:
    # 8 conditions x 6 flights, the condition offset dominating (as in the M100 data: the
    # residuals trend with wind and programmed speed)
    real, pred, g = _clustered(8, 6, 6.0, 1.0, 2)
    iid = st.bootstrap_ci((real, pred), st.mape, n_boot=1000, seed=3)
    clu = st.bootstrap_ci((real, pred), st.mape, n_boot=1000, seed=3, groups=g)
    assert clu[1] - clu[0] > 1.8 * (iid[1] - iid[0])
    # coverage of the mean absolute error over repeated samples of the same population: the
    # i.i.d. interval treats 48 flights as 48 independent ones and covers far less often
    truth = np.mean(np.abs(np.random.default_rng(9).normal(0, 6.0, 200000)
                           + np.random.default_rng(10).normal(0, 1.0, 200000)))  # fmt: skip
    hits = {"iid": 0, "cluster": 0}
    for rep in range(40):
        r, p, gg = _clustered(8, 6, 6.0, 1.0, 100 + rep)
        a = st.bootstrap_ci((r, p), st.mape, n_boot=200, seed=rep)
        b = st.bootstrap_ci((r, p), st.mape, n_boot=200, seed=rep, groups=gg)
        hits["iid"] += a[0] <= truth <= a[1]
        hits["cluster"] += b[0] <= truth <= b[1]
    assert hits["cluster"] >= 30 and hits["iid"] <= hits["cluster"] - 8


def test_cluster_bootstrap_is_deterministic_and_order_free() -> None:
    real, pred, g = _clustered(6, 4, 5.0, 1.0, 4)
    a = st.bootstrap_ci((real, pred), st.mape, n_boot=200, seed=1, groups=g)
    perm = np.random.default_rng(0).permutation(real.size)
    labels = np.array([f"c{k}" for k in g])
    b = st.bootstrap_ci((real, pred), st.mape, n_boot=200, seed=1, groups=labels)
    c = st.bootstrap_ci((real[perm], pred[perm]), st.mape, n_boot=200, seed=1, groups=labels[perm])
    assert a == st.bootstrap_ci((real, pred), st.mape, n_boot=200, seed=1, groups=g)
    assert b == pytest.approx(c)  # the groups' order is their labels', not the rows'
    bca = st.bootstrap_ci((real, pred), st.mape, n_boot=200, seed=1, groups=g, method="bca")
    assert np.isfinite(bca).all()
    with pytest.raises(ValueError, match="labels for"):
        st.bootstrap_ci((real, pred), st.mape, groups=g[:-1])
    with pytest.raises(ValueError, match="empty labels"):
        st.bootstrap_ci((real, pred), st.mape, groups=[None] * real.size)


def test_table2_says_which_resampling_its_interval_is() -> None:
    real, pred, g = _clustered(8, 5, 6.0, 1.0, 6)
    fr = pd.DataFrame({"payload_g": 0, "energy_real_wh": real, "energy_sim_wh": pred,
                       "condition": g})  # fmt: skip
    plain = st.table2(fr, n_boot=300, seed=2)
    clu = st.table2(fr, n_boot=300, seed=2, cluster_col="condition", cluster_label="conditions")
    assert plain.loc[0, "mape_ci_method"].startswith("i.i.d. bootstrap of flights")
    assert plain.loc[0, "mape_ci_lo"] == plain.loc[0, "mape_ci_iid_lo"]
    assert "cluster bootstrap: whole conditions resampled" in clu.loc[0, "mape_ci_method"]
    assert clu.loc[0, "n_clusters"] == 8 and plain.loc[0, "n_clusters"] == 40
    assert clu.loc[0, "mape_ci_iid_hi"] == plain.loc[0, "mape_ci_hi"]
    w = clu.loc[0, "mape_ci_hi"] - clu.loc[0, "mape_ci_lo"]
    assert w > clu.loc[0, "mape_ci_iid_hi"] - clu.loc[0, "mape_ci_iid_lo"]
    # fewer than 3 clusters: no cluster interval (the i.i.d. one stays, for comparison)
    two = st.table2(fr.assign(condition=g % 2), n_boot=100, cluster_col="condition")
    assert np.isnan(two.loc[0, "mape_ci_lo"]) and np.isfinite(two.loc[0, "mape_ci_iid_lo"])
    assert "2 cluster(s) < 3" in two.loc[0, "note"]
    with pytest.raises(ValueError, match="condition"):
        st.table2(fr.drop(columns="condition"), cluster_col="condition")
