"""strand: curvature-driven curves and filaments without the stiffness of curvature (Hou, Klapper &
Si 1998), driven from Python, and its output folders read back.

    import strand
    sim = strand.Simulation("kirchhoff", config="share/configs/rod.toml", output="runs/rod")
    sim.run()                      # the runner's run: the same numbers, the same output folder
    sim.diagnostics["twist"]       # name -> 1-D numpy array over the rows, t included
    sim.diagnostics_table()        # the same as a pandas DataFrame (when pandas is installed)
    run = strand.load("runs/rod")  # any output folder: .vtp, .csv twins or run.h5

The simulation (Simulation, models, default_config, schemes, Curve and the exceptions) is the
compiled extension strand._strand; the loader (load, Run, Snapshot) is strand.folder, pure
Python (numpy; h5py for run.h5), and works without the extension, in a build without the
Python module too.
"""
from .folder import MissingDependency, Run, Snapshot, Snapshots, diagnostics_table, load

__all__ = ["MissingDependency", "Run", "Snapshot", "Snapshots", "diagnostics_table", "load"]
try:
    from . import _strand
except ModuleNotFoundError as _e:  # a build without the extension: the loader only
    if _e.name != __name__ + "._strand":
        raise
    _missing = str(_e)

    def __getattr__(name):
        raise AttributeError(f"strand.{name}: this strand package has no compiled extension "
                             f"(a build with STRAND_PYTHON=OFF: {_missing}); strand.load works without it")
else:
    # The extension's names (Simulation, Curve, models, ..., the exceptions) are the package's.
    _names = [k for k in dir(_strand) if not k.startswith("_")]
    globals().update({k: getattr(_strand, k) for k in _names})
    __all__ += _names
    _strand.Simulation.diagnostics_table = Run.diagnostics_table
    __version__ = _strand.__version__
