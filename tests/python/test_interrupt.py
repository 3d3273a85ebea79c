"""Ctrl-C from Python stops a long run promptly and cleanly (docs/python.md, "Interrupting"): a
SIGINT sent while the study runs with the GIL released raises KeyboardInterrupt within a fraction
of a second, and the module works normally afterwards."""

import os
import signal
import threading
import time

import pytest

import rfekit
from conftest import ONSHORE

# Time from the signal to KeyboardInterrupt: the 20 ms polling interval, the candidate
# simulations in flight (a few ms each on the reduced model) and a loaded CI machine.
PROMPT_SECONDS = 1.0


def interrupt_after(seconds):
    sent = {}

    def send():
        sent["at"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(seconds, send)
    timer.start()
    return timer, sent


def test_ctrl_c_stops_an_optimisation_promptly():
    model = rfekit.load_model(ONSHORE)
    # 100 starts of 600 evaluations: minutes of work, far beyond the test's patience.
    timer, sent = interrupt_after(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        rfekit.optimize(model, starts=100, max_evaluations=600, threads=2)
    end = time.monotonic()
    timer.join()
    assert "at" in sent, "the signal was not sent: the run ended before it"
    assert end - sent["at"] < PROMPT_SECONDS
    assert end - start < 0.5 + PROMPT_SECONDS
    # Nothing is left running or broken: the next run gives the usual numbers.
    again = rfekit.optimize(model, max_evaluations=10, rigid=False, verify=False)
    assert again.objective < again.initial_objective + 1e-12


def test_ctrl_c_stops_a_simulation_promptly():
    # The modal boom with an RK4 step of 1 us: millions of steps, seconds of integration.
    model = rfekit.load_model(ONSHORE)
    timer, sent = interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        rfekit.simulate(model, modes=3, dt=1e-6)
    end = time.monotonic()
    timer.join()
    assert "at" in sent
    assert end - sent["at"] < PROMPT_SECONDS
    assert rfekit.simulate(model, boom="rigid").ok
