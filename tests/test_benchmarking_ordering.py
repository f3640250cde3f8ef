"""The paper's ordering claims on constructed rows."""

from test_benchmarking_aggregate import result

from singingbot.benchmarking import check_ordering, format_ordering, summarize_row


def rows(ours_r0, rt_r0, nnr_r0=0.3, ours_edr=0.05, lse=False):
    def row(label, r0, edr):
        return summarize_row(label, [result(r0=r0, best=r0 + 0.1, offset=0, edr=edr, fid=0.5, lse_d=None)])

    return {
        "rt": row("RT", rt_r0, 0.01),
        "nnr": row("NNR", nnr_r0, 0.02),
        "zhu": row("Zhu et al.", 0.25, 0.03),
        "ours": row("Ours", ours_r0, ours_edr),
    }


def by(checks, metric, claim):
    return next(c for c in checks if c["metric"] == metric and c["claim"] == claim)


def test_ordering_holds():
    checks = check_ordering(rows(0.6, 0.1), "ours", ["rt", "nnr", "zhu"], worst="rt")
    assert by(checks, "envelope_sync_r0", "best")["holds"] is True
    assert by(checks, "envelope_sync_r0", "best")["detail"] == "0.600 vs best baseline NNR 0.300"
    assert by(checks, "envelope_sync_r0", "worst")["holds"] is True
    assert by(checks, "envelope_sync_r0", "worst")["detail"] == "0.100 vs next-worst Zhu et al. 0.250"
    assert by(checks, "edr", "best")["holds"] is True
    # no claim about EDR "worst", fidelity, or the unranked offset
    assert not [c for c in checks if c["metric"] in ("fidelity", "envelope_sync_offset")]
    assert not [c for c in checks if c["metric"] == "edr" and c["claim"] == "worst"]


def test_ordering_fails_and_ties_fail():
    checks = check_ordering(rows(0.3, 0.4, nnr_r0=0.3, ours_edr=0.02), "ours", ["rt", "nnr", "zhu"], worst="rt")
    assert by(checks, "envelope_sync_r0", "best")["holds"] is False  # RT 0.4 beats Ours 0.3
    assert by(checks, "envelope_sync_r0", "worst")["holds"] is False
    assert by(checks, "edr", "best")["holds"] is False  # tie with NNR 0.02 is not "best"


def test_unavailable_metric_not_checked():
    checks = check_ordering(rows(0.6, 0.1), "ours", ["rt", "nnr", "zhu"], worst="rt")
    lse = by(checks, "lse_d", "best")
    assert lse["holds"] is None
    assert lse["detail"] == "not checked: Ours or a compared row has no value (no SyncNet weights given)"


def test_lower_is_better_for_lse_d():
    def row(label, d):
        return summarize_row(label, [result(lse_d=d)])

    r = {"rt": row("RT", 14.0), "nnr": row("NNR", 12.0), "zhu": row("Zhu", 12.5), "ours": row("Ours", 11.0)}
    checks = check_ordering(r, "ours", ["rt", "nnr", "zhu"], worst="rt")
    assert by(checks, "lse_d", "best")["holds"] is True
    assert by(checks, "lse_d", "worst")["holds"] is True
    r["ours"] = row("Ours", 15.0)
    checks = check_ordering(r, "ours", ["rt", "nnr", "zhu"], worst="rt")
    assert by(checks, "lse_d", "best")["holds"] is False
    assert by(checks, "lse_d", "worst")["holds"] is False  # Ours 15.0 is worse than RT 14.0


def test_status_row_is_not_checked_and_format():
    r = rows(0.6, 0.1)
    r["ours"] = summarize_row("Ours (avatar-driven)", [], status="needs avatar videos")
    checks = check_ordering(r, "ours", ["rt", "nnr", "zhu"], worst="rt")
    assert all(c["holds"] is None for c in checks if c["claim"] == "best")
    line = format_ordering([by(checks, "edr", "best")])[0]
    assert line.startswith("- EDR: Ours (avatar-driven) best vs every baseline: NOT CHECKED (not checked:")
