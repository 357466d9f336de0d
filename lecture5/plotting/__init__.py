"""Drawing: functions that take a matplotlib ``ax`` plus data and return the artists they made.

One module per simulation topic; :mod:`lecture5.plotting.style` holds the shared,
colour-blind-safe palette (Okabe & Ito 2008).
"""
