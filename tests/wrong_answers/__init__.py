"""Plausible wrong answers, one module per chapter: ``WRONG = {label: {grade_id: source}}``."""
