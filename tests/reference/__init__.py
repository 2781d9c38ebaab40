"""Independent references for the tests: plain-Python models and numbers from outside the code.

``models``: the thesis and MMG models written out afresh in plain Python (``math`` scalars, one
ship at a time, no shiplab kernel); ``benchmarks/bench_step.py`` times them as its baseline.
``published``: values transcribed from published sources (``shared/reference/``, the thesis's
pilot cards), each with its source and status.
"""
