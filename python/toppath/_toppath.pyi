"""Type stubs of the extension module toppath._toppath (units: s, m, rad, N m)."""

import os
from typing import Dict, List, Optional, Union

import numpy as np
import numpy.typing as npt

class Error(Exception):
    """Base class of every toppath error."""

class InvalidInput(Error):
    """A scenario file or value is unreadable, malformed or inconsistent (file:line: field)."""

class Infeasible(Error):
    """The problem has no solution, found before any solve."""

class SolverFailed(Error):
    """A solver could not run."""

class OutputError(Error):
    """An output could not be made or written."""

class NotCertified(Error):
    """A motion that is not certified was asked for as a result."""

class Status:
    """How the solve of one robot ended (compare with ==, e.g. status == Status.Certified)."""

    Certified: "Status"
    NotCertified: "Status"
    CannotBeAvoided: "Status"
    SolverFailed: "Status"
    Skipped: "Status"
    @property
    def name(self) -> str:
        """E.g. "Certified", as in result.json."""

class Scenario:
    """A validated scenario: robots, paths, limits, obstacles and settings."""

    @staticmethod
    def from_file(path: Union[str, os.PathLike[str]]) -> "Scenario": ...
    @staticmethod
    def from_string(
        text: str,
        base_dir: Optional[Union[str, os.PathLike[str]]] = None,
        file_label: str = "<string>",
    ) -> "Scenario": ...
    @property
    def name(self) -> str: ...
    @property
    def robots(self) -> List[str]: ...
    def set_intervals(self, intervals: int) -> None: ...
    def set_eps(self, eps: float) -> None:
        """Clearance of every pair (m)."""
    def set_gamma_t(self, gamma_t: float) -> None: ...
    def set_gamma_e(self, gamma_e: float) -> None: ...
    def set_max_iterations(self, max_iterations: int) -> None: ...
    def solve(self, solver: Optional[str] = None) -> "ScenarioResult":
        """Solves every robot (the GIL is released); solver: "ipopt", "reachability" or
        "clarabel" for free-space robots (default: the one that goes with the file's
        solver.backend, the reachability analysis where it proves its profile optimal, else
        Ipopt); raises Infeasible or SolverFailed."""

class ScenarioResult:
    @property
    def robots(self) -> List["RobotResult"]: ...
    @property
    def certified(self) -> bool: ...
    def robot(self, name: str) -> "RobotResult": ...
    def to_json(self) -> str: ...
    def write(
        self, directory: Union[str, os.PathLike[str]], uncertified: bool = False
    ) -> List[os.PathLike[str]]:
        """Writes result.json, the certified motions' CSVs and the plots; raises OutputError."""

class RobotResult:
    @property
    def name(self) -> str: ...
    @property
    def status(self) -> Status: ...
    @property
    def solver_status(self) -> Optional[str]: ...
    @property
    def message(self) -> str: ...
    @property
    def duration(self) -> float:
        """Motion time T (s); NaN without a motion."""
    @property
    def energy(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def free_space_duration(self) -> float: ...
    @property
    def min_clearance(self) -> float:
        """Smallest clearance over all pairs on the fine grid (m)."""
    @property
    def result_json(self) -> str: ...
    def sample(self, rate_hz: float) -> Dict[str, npt.NDArray[np.float64]]:
        """t, s, sdot (samples,) and q, qdot, qddot, tau (samples, dof) of the certified motion."""
    def sample_uncertified(self, rate_hz: float) -> Dict[str, npt.NDArray[np.float64]]: ...

class Robot:
    """A serial robot: kinematics, inertias and joint limits of a chain."""

    @staticmethod
    def from_urdf(path: Union[str, os.PathLike[str]], base: str, tip: str) -> "Robot": ...
    @staticmethod
    def panda() -> "Robot": ...
    @staticmethod
    def ur5() -> "Robot": ...
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    def frame_pose(self, q: npt.ArrayLike, frame: str) -> npt.NDArray[np.float64]:
        """World placement of a frame at q: a 4x4 homogeneous transform (m)."""
    def inverse_dynamics(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike
    ) -> npt.NDArray[np.float64]:
        """Joint torques (N m) by the recursive Newton-Euler algorithm."""

class JointPath:
    """A geometric path in joint space, s in [0, 1]."""

    @staticmethod
    def line(start: npt.ArrayLike, end: npt.ArrayLike) -> "JointPath":
        """The straight line from start to end (rad or m, one value per joint)."""
    @staticmethod
    def spline(waypoints: npt.ArrayLike) -> "JointPath":
        """The C2 cubic spline through waypoints (shape (waypoints, dof))."""
    @staticmethod
    def cartesian_line(
        robot: "Robot",
        frame: str,
        start: npt.ArrayLike,
        end: npt.ArrayLike,
        seed: npt.ArrayLike,
        orientation: str = "interpolated",
        offset: Optional[npt.ArrayLike] = None,
    ) -> "JointPath":
        """The straight line of a frame between two 4x4 world placements (m), by IK from seed."""
    @property
    def dof(self) -> int: ...
    @property
    def path_interval(self) -> npt.NDArray[np.float64]: ...
    @property
    def waypoints(self) -> None: ...
    def __call__(
        self, s: Union[float, npt.ArrayLike], order: int = 0
    ) -> npt.NDArray[np.float64]:
        """q, q' or q'' (order 0, 1, 2) at s: shape (dof,) or (len(s), dof); toppra takes the
        path as it is."""
    def eval(self, s: Union[float, npt.ArrayLike]) -> npt.NDArray[np.float64]: ...
    def evald(self, s: Union[float, npt.ArrayLike]) -> npt.NDArray[np.float64]: ...
    def evaldd(self, s: Union[float, npt.ArrayLike]) -> npt.NDArray[np.float64]: ...

class Limits:
    """Joint limits: torques (N m), velocities (rad/s), optional accelerations (rad/s^2)."""

    @staticmethod
    def from_robot(
        robot: Robot,
        torque: Optional[npt.ArrayLike] = None,
        velocity: Optional[npt.ArrayLike] = None,
        acceleration: Optional[npt.ArrayLike] = None,
    ) -> "Limits": ...
    @property
    def torque(self) -> List[float]: ...
    @property
    def velocity(self) -> List[float]: ...

class FreeSpaceResult:
    """A solved free-space problem (5)."""

    @property
    def duration(self) -> float:
        """Motion time T (s)."""
    @property
    def status(self) -> str: ...
    @property
    def backend(self) -> str: ...
    @property
    def iterations(self) -> int: ...
    @property
    def certified(self) -> bool: ...
    @property
    def total_seconds(self) -> float:
        """Wall time of the solve in Rust (s)."""
    def check(self) -> Dict[str, float]: ...
    def grid(self) -> Dict[str, npt.NDArray[np.float64]]: ...
    def sample(self, rate_hz: float) -> Dict[str, npt.NDArray[np.float64]]:
        """The certified motion; raises NotCertified when a limit is exceeded."""
    def sample_uncertified(self, rate_hz: float) -> Dict[str, npt.NDArray[np.float64]]: ...

def solve_free_space(
    robot: Robot,
    path: JointPath,
    limits: Limits,
    intervals: int = 100,
    backend: str = "reachability",
    start_speed: float = 0.0,
    end_speed: float = 0.0,
    max_iterations: Optional[int] = None,
) -> FreeSpaceResult:
    """Solves the free-space problem (5) (the GIL is released); raises SolverFailed when the
    backend ends without a solution."""
