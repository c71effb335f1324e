"""ParaView's pvbatch off-screen, under xvfb-run, for the scripts that render with it
(share/repro/sec75.py's galleries, share/plot/test_paraview_rod.py).

The display search starts at a number spread by the PID (xvfb-run -n, then -a), so concurrent
renderings do not race for one display. On a loaded machine pvbatch now and then aborts before it
renders because its X server connection failed (vtkXOpenGLRenderWindow: "bad X server
connection", in CreateAWindow): the environment's failure, not the script's, so such a start is
tried again, up to STARTS times; any other outcome is returned as it is.
"""
import os
import subprocess
import time

STARTS = 6


def no_x_server(done):
    return "bad X server connection" in done.stderr or "CreateAWindow" in done.stderr


def pvbatch(script, *args, log_dir=None):
    """subprocess.run of pvbatch SCRIPT ARGS (output captured); with log_dir, each failed start's
    stderr is kept there as pvbatch_<start>.err."""
    for start in range(STARTS):
        display = str(100 + os.getpid() % 800 + 10 * start)
        done = subprocess.run(["xvfb-run", "-n", display, "-a", "pvbatch", script, *args], capture_output=True,
                              text=True, stdin=subprocess.DEVNULL)
        if not no_x_server(done):
            return done
        if log_dir:
            with open(os.path.join(log_dir, f"pvbatch_{start}.err"), "w") as f:
                f.write(done.stderr)
        time.sleep(1)
    return done
