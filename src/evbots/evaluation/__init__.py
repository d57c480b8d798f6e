"""Post-evolution evaluation (dissertation chapter 6): tournaments against a fixed
controller and their statistics. See docs/evaluation.md."""

from evbots.evaluation.stats import outcome_record, wilson_interval

__all__ = ["outcome_record", "wilson_interval"]
