"""Ctrl-C during a run: the SIGINT handler gyro-py installs while a run is under way
(gyro-py/src/lib.rs, `sigint`). Each case is a Python process of its own that sends
itself SIGINT, since the handler and the stop it requests are process-wide."""

import signal
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="the SIGINT handler is unix-only")

PRELUDE = """
import os, signal, sys, threading, time
import gyro

# A process started with SIGINT ignored (a background job of a script, nohup) has no
# KeyboardInterrupt, and its children inherit that; these cases are about a terminal's
# Ctrl-C, so each starts from Python's default handler.
signal.signal(signal.SIGINT, signal.default_int_handler)

# About 12 s of work uninterrupted (a 1e5 s run takes 1.2 s on the CI machine).
LONG = dict(duration=1e6, dt_out=100.0)

def ctrl_c_in(seconds):
    threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT)).start()

def since(t0):
    return round(time.monotonic() - t0, 2)
"""


def python(body: str, timeout: float = 60) -> subprocess.CompletedProcess:
    script = textwrap.dedent(PRELUDE) + textwrap.dedent(body)
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=timeout)


def lines(p: subprocess.CompletedProcess) -> list:
    assert p.returncode == 0, p.stderr
    return p.stdout.splitlines()


def seconds(line: str) -> float:
    return float(line.split()[-1])


def test_ctrl_c_interrupts_a_run():
    out = lines(
        python(
            """
            ctrl_c_in(0.5)
            t0 = time.monotonic()
            try:
                gyro.simulate(**LONG)
            except KeyboardInterrupt:
                print("interrupted after", since(t0))
            # The process goes on: a new run works to its end.
            print("then", gyro.simulate(duration=1).summary["final"]["t"])
            """
        )
    )
    assert out[0].startswith("interrupted after"), out
    assert seconds(out[0]) < 3.0
    assert out[1] == "then 1.0"


def test_ctrl_c_interrupts_a_parallel_study():
    # The default power map is 325 cases of 2,000 forcing periods each: minutes of work.
    out = lines(
        python(
            """
            ctrl_c_in(0.5)
            t0 = time.monotonic()
            try:
                gyro.power_map()
            except KeyboardInterrupt:
                print("interrupted after", since(t0))
            """
        )
    )
    assert out[0].startswith("interrupted after"), out
    assert seconds(out[0]) < 3.0


def test_python_s_own_handler_is_back_between_runs():
    # Were ours left installed, Ctrl-C between runs would also ask every later run to stop.
    out = lines(
        python(
            """
            gyro.simulate(duration=1)
            ctrl_c_in(0.1)
            try:
                time.sleep(5)
            except KeyboardInterrupt:
                print("sleep interrupted")
            print("then", gyro.simulate(duration=1).summary["final"]["t"])
            assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
            """
        )
    )
    assert out == ["sleep interrupted", "then 1.0"]


def test_the_handler_is_ours_only_while_a_run_is_under_way():
    # SIGINT's action as the C library holds it (struct sigaction starts with the handler
    # on Linux and macOS alike).
    out = lines(
        python(
            """
            import ctypes
            libc = ctypes.CDLL(None, use_errno=True)
            def action():
                buf = ctypes.create_string_buffer(512)
                assert libc.sigaction(signal.SIGINT, None, buf) == 0
                return ctypes.c_void_p.from_buffer(buf).value
            before = action()
            t = threading.Thread(target=lambda: gyro.simulate(duration=1e5, dt_out=100.0))
            t.start()
            time.sleep(0.3)
            during = action()
            t.join()
            print("during", during != before, "after", action() == before)
            """
        )
    )
    assert out == ["during True after True"]


def test_a_handler_of_the_user_s_is_called_and_the_run_stops():
    out = lines(
        python(
            """
            calls = []
            signal.signal(signal.SIGINT, lambda *a: calls.append("handler"))
            ctrl_c_in(0.5)
            t0 = time.monotonic()
            try:
                gyro.simulate(**LONG)
            except gyro.RunError as e:
                print(calls, str(e).splitlines()[0], "after", since(t0))
            """
        )
    )
    assert out[0].startswith("['handler'] the run failed: interrupted at t = "), out
    assert seconds(out[0]) < 3.0


def test_with_the_default_action_ctrl_c_ends_the_process():
    p = python(
        """
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        ctrl_c_in(0.5)
        gyro.simulate(**LONG)
        print("not reached")
        """,
        timeout=10,
    )
    assert p.returncode == -signal.SIGINT, (p.returncode, p.stdout, p.stderr)
    assert p.stdout == ""


def test_an_ignored_sigint_leaves_the_run_alone():
    out = lines(
        python(
            """
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            ctrl_c_in(0.3)
            print("finished at", gyro.simulate(duration=1e5, dt_out=100.0).summary["final"]["t"])
            """
        )
    )
    assert out == ["finished at 100000.0"]


def test_ctrl_c_stops_the_runs_of_every_thread():
    # A run on a thread that is not the main one cannot raise KeyboardInterrupt (only the
    # main thread runs Python's handler): it raises RunError, and the main thread's run
    # KeyboardInterrupt.
    out = lines(
        python(
            """
            seen = []
            def background():
                try:
                    gyro.simulate(**LONG)
                    seen.append("finished")
                except gyro.RunError as e:
                    seen.append(str(e).splitlines()[0])
            t = threading.Thread(target=background)
            t.start()
            ctrl_c_in(0.5)
            t0 = time.monotonic()
            try:
                gyro.simulate(**LONG)
            except KeyboardInterrupt:
                print("main interrupted after", since(t0))
            t.join()
            print("thread", seen[0], "after", since(t0))
            print("then", gyro.simulate(duration=1).summary["final"]["t"])
            """
        )
    )
    assert out[0].startswith("main interrupted after"), out
    assert out[1].startswith("thread the run failed: interrupted at t = "), out
    assert seconds(out[0]) < 3.0 and seconds(out[1]) < 3.0
    assert out[2] == "then 1.0"
