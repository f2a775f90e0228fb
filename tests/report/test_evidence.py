"""The report's evidence (pretwist.report.evidence): every claim meets its tolerance.  The report prints
these same objects, so its validation table is what this test asserts."""

from __future__ import annotations

import pytest

from pretwist.report.evidence import EVIDENCE


@pytest.mark.parametrize("check", EVIDENCE, ids=[c.__name__ for c in EVIDENCE])
def test_every_claim_of_the_report_holds(check) -> None:
    evidence = check()
    assert evidence.claim and evidence.method and evidence.capability
    assert 0.0 <= evidence.error <= evidence.tolerance, (evidence.claim, evidence.error, evidence.tolerance)
