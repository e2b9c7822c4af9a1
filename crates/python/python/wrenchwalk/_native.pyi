"""Type stubs of the extension module ``wrenchwalk._native`` (re-exported by ``wrenchwalk``)."""

from os import PathLike
from typing import Any, Iterable, Literal, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Scenario = Union[str, Mapping[str, Any]]
Solver = Literal["auto", "native", "clarabel"]

BUILT_IN: list[str]
__version__: str

class Contacts:
    """Contact points with their inward normals and Coulomb friction coefficients."""

    def __init__(
        self,
        positions: ArrayLike,
        normals: ArrayLike,
        friction: Union[float, ArrayLike],
        reference: Optional[Sequence[float]] = None,
    ) -> None: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def normals(self) -> npt.NDArray[np.float64]: ...
    @property
    def friction(self) -> npt.NDArray[np.float64]: ...
    @property
    def reference(self) -> Tuple[float, float, float]: ...
    def __len__(self) -> int: ...

class WrenchCone:
    """The contact wrench cone of a set of contacts (exact friction cones by default)."""

    def __init__(
        self,
        contacts: Contacts,
        model: Union[Literal["exact"], int, None] = None,
        solver: Solver = "auto",
    ) -> None: ...
    def nearest(self, w: ArrayLike) -> dict[str, Any]:
        """`distance`, `nearest`, `forces`, `inside`, `iterations`, `solver`; arrays for (n, 6)."""
    @overload
    def contains(self, w: Sequence[float]) -> bool: ...
    @overload
    def contains(self, w: ArrayLike) -> Union[bool, npt.NDArray[np.bool_]]: ...
    def ray(
        self, origin: ArrayLike, direction: ArrayLike
    ) -> Union[Optional[Tuple[float, float]], npt.NDArray[np.float64]]:
        """(λmin, λmax or inf), None when the ray misses; (n, 2) with NaN rows when batched."""
    def __len__(self) -> int: ...

def static_domain(
    contacts: Contacts, mass: float = 75.0, directions: int = 64
) -> dict[str, Any]:
    """`empty`, `polygon` (k, 2), `center`, `interior`, `clipped`, `clip_radius`."""

def pose_matrix(pose: ArrayLike) -> npt.NDArray[np.float64]:
    """(4, 4) for a pose's seven columns x y z qw qx qy qz (7,); (n, 4, 4) for (n, 7)."""

class Robot:
    """A robot read from its URDF, unmodified."""

    @staticmethod
    def from_urdf(path: Union[str, PathLike[str]]) -> "Robot": ...
    @property
    def name(self) -> str: ...
    @property
    def dof_names(self) -> list[str]: ...
    @property
    def link_names(self) -> list[str]: ...
    @property
    def mass(self) -> float: ...
    @property
    def warnings(self) -> list[str]: ...
    def zero_configuration(self) -> npt.NDArray[np.float64]: ...
    def com(
        self, q: ArrayLike, root_pose: Optional[ArrayLike] = None
    ) -> npt.NDArray[np.float64]: ...
    def fk(
        self, q: ArrayLike, link: str, root_pose: Optional[ArrayLike] = None
    ) -> npt.NDArray[np.float64]: ...
    def leg_ik(
        self,
        side: Literal["left", "right"],
        sole_pose: ArrayLike,
        q: ArrayLike,
        root_pose: Optional[ArrayLike] = None,
        sole_link: Optional[str] = None,
    ) -> Tuple[npt.NDArray[np.float64], dict[str, Any]]: ...

class Pattern:
    """A generated walking pattern: one row per sample, as numpy columns."""

    @property
    def t(self) -> npt.NDArray[np.float64]: ...
    @property
    def phase(self) -> list[str]: ...
    @property
    def step(self) -> npt.NDArray[np.int64]: ...
    @property
    def footholds(self) -> npt.NDArray[np.int64]: ...
    @property
    def com(self) -> npt.NDArray[np.float64]: ...
    @property
    def com_velocity(self) -> npt.NDArray[np.float64]: ...
    @property
    def com_acceleration(self) -> npt.NDArray[np.float64]: ...
    @property
    def angular_momentum_rate(self) -> npt.NDArray[np.float64]: ...
    @property
    def pelvis(self) -> npt.NDArray[np.float64]: ...
    @property
    def left_sole(self) -> npt.NDArray[np.float64]: ...
    @property
    def right_sole(self) -> npt.NDArray[np.float64]: ...
    @property
    def joints(self) -> npt.NDArray[np.float64]: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def steps(self) -> int: ...
    @property
    def duration(self) -> float: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    def csv(self) -> str: ...
    def to_csv(self, path: Union[str, PathLike[str]]) -> None: ...
    def __len__(self) -> int: ...

def walk(
    scenario: Optional[Scenario] = None,
    *,
    solver: Solver = "auto",
    angular_momentum: bool = True,
    whole_body_com: bool = True,
    swing_margin: Optional[float] = None,
) -> Pattern: ...
def walk_many(
    scenarios: Iterable[Scenario],
    threads: Optional[int] = None,
    *,
    solver: Solver = "auto",
    angular_momentum: bool = True,
    whole_body_com: bool = True,
    swing_margin: Optional[float] = None,
) -> list[Pattern]: ...
def check(
    pattern: Union[Pattern, str, PathLike[str]], scenario: Scenario, **tolerances: float
) -> dict[str, Any]:
    """The report of `wrenchwalk check` (audit.json) as a dict, with `passed`."""

def replay(
    pattern: Union[Pattern, str, PathLike[str]],
    scenario: Scenario,
    *,
    ideal: bool = False,
    open_loop: bool = False,
    effort_limits: bool = True,
    stiffness: Optional[float] = None,
    damping: Optional[float] = None,
    time_step: Optional[float] = None,
    substeps: Optional[int] = None,
    push: Optional[Tuple[float, float, float, float]] = None,
    meshes: bool = True,
    package_path: Sequence[Union[str, PathLike[str]]] = (),
) -> dict[str, Any]: ...
