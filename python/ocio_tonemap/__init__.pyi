import os
from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

class Error(ValueError): ...

from ._core import ExposureAdapter as ExposureAdapter

def bundled_config() -> str: ...
def measure(
    rgb: Union[npt.NDArray[np.float32], npt.NDArray[np.float16], npt.NDArray[np.float64]],
    look: str,
    config: Union[str, os.PathLike[str], None] = ...,
    nits_per_unit: Optional[float] = ...,
    threads: int = ...,
) -> dict[str, Any]: ...
def set_exposure(processor: Any, stops: float) -> None: ...
def look_processor(config: Any, look: str, src: str = ..., dst: str = ..., optimization: Any = ...) -> Any: ...
def tonemap(
    rgb: npt.NDArray[Any], operator: str = ..., display: str = ..., nits_per_unit: Optional[float] = ...,
    threads: int = ..., **options: Any
) -> tuple[npt.NDArray[np.float32], dict[str, Any]]: ...
def tmqi(hdr: npt.NDArray[Any], ldr: npt.NDArray[Any], threads: int = ...) -> dict[str, Any]: ...
def tagged_looks(config: Union[str, os.PathLike[str], None] = ...) -> list[str]: ...
