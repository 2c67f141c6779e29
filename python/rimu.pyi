# SPDX-License-Identifier: GPL-3.0-or-later
"""Type stub of the rimu module (python/src). Arrays are NumPy arrays; every function raises
rimu.Error with the one-line message the rimu command line prints for the same mistake."""
import os
from typing import Any, Literal, Sequence, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

class Error(ValueError): ...

_Path = Union[str, os.PathLike[str]]
_Taus = Union[str, Sequence[float]]
_Kind = Literal["oadev", "adev", "mdev", "hdev"]
_InputKind = Literal["rate", "integrated", "increments", "auto"]
_F64 = npt.NDArray[np.float64]

class AllanResult(TypedDict):
    tau_s: _F64
    dev: _F64
    lo: _F64
    hi: _F64
    edf: _F64
    n: npt.NDArray[np.uint64]
    m: npt.NDArray[np.int64]
    alpha: npt.NDArray[np.int32]
    alpha_identified: npt.NDArray[np.bool_]
    noise: list[str]
    kind: str
    input_kind: str
    tau0_s: float
    samples: int
    gaps: int
    confidence: float

class NoiseParamsResult(TypedDict, total=False):
    params: dict[str, dict[str, Any] | None]
    readout: dict[str, dict[str, Any] | None]
    not_determined: dict[str, str]
    fit: dict[str, Any]
    motion: dict[str, Any]

class DecodeStats(TypedDict):
    frames: int
    crc_errors: int
    gaps: int
    skipped_bytes: int
    unknown_packets: int
    truncated: int
    lost_packets: int
    malformed: int
    held_dropped: int
    invalid_samples: int
    first_problem: str

class Recording(TypedDict, total=False):
    path: str
    format: str
    stats: DecodeStats
    decode_threads: int
    ignored_columns: list[str]
    gaps: list[dict[str, Any]]
    annotations: list[dict[str, Any]]
    events: list[dict[str, Any]]
    device_info: dict[str, Any] | None
    boards: dict[str, Any]
    stim300: dict[str, Any]
    ahrs: dict[str, Any]
    imu: dict[str, Any]
    fused: dict[str, Any]
    device_fused: dict[str, Any]
    link_stats: dict[str, Any]

def read(
    path: _Path,
    format: Literal["auto", "rimu", "stim300", "st-datalog", "csv", "rimu-csv"] = "auto",
    rate: float = 0.0,
    csv_columns: str = "",
    csv_units: str = "",
    stim300_acc_range_g: int = 10,
    threads: int = 0,
) -> Recording: ...
def allan(
    x: npt.ArrayLike,
    rate: float,
    kind: _Kind = "oadev",
    taus: _Taus = "octave",
    input_kind: _InputKind = "rate",
    confidence: float = 0.683,
    stable32_limit: bool = True,
    threads: int | None = None,
) -> AllanResult: ...
def noise_params(
    x: npt.ArrayLike,
    rate: float,
    sensor: Literal["gyro", "accel"] = "gyro",
    kind: _Kind = "oadev",
    taus: _Taus = "octave",
    input_kind: _InputKind = "rate",
    confidence: float = 0.683,
    t0_s: float = 0.0,
) -> NoiseParamsResult: ...

class WeightsResult(TypedDict):
    table: dict[str, Any]
    method: str
    boards: list[str]
    excluded: list[str]
    source: str
    predicted: dict[str, dict[str, dict[str, dict[str, float | None]]] | None]
    refused: dict[str, str]
    best_board: dict[str, dict[str, dict[str, dict[str, Any]]]]
    warning: str

def weights(
    allan: Union[_Path, dict[str, Any]],
    method: Literal["paper", "inverse-variance", "equal"],
    mounting: _Path | None = None,
    batch: str = "",
    exclude: Sequence[str] = [],
    accept_readout: bool = False,
) -> WeightsResult: ...

class SimulateResult(TypedDict):
    path: str
    bytes: int
    duration_s: float
    rate_hz: float

def simulate(
    out: _Path | None = None,
    profile: Literal["static", "turntable", "tumble", "flight"] = "static",
    duration: float | None = None,
    rate: float = 125.0,
    latitude: float | None = None,
    seed: int = 1,
    faults: Sequence[str] = [],
    config: _Path | None = None,
    truth: _Path | None = None,
) -> SimulateResult | bytes: ...

class FuseResult(TypedDict):
    path: str
    format: str
    samples: int
    fused: dict[str, Any]
    events: dict[str, Any]
    stats: dict[str, Any]

def fuse(
    path: _Path,
    weights: _Path,
    mounting: _Path | None = None,
    lever_arm: bool = True,
    fdi: bool = True,
    false_alarm: float = 1e-09,
    restore: float = 5.0,
    format: Literal["auto", "rimu", "stim300", "st-datalog", "csv", "rimu-csv"] = "auto",
    rate: float = 0.0,
    csv_columns: str = "",
    csv_units: str = "",
    stim300_acc_range_g: int = 10,
) -> FuseResult: ...

class AttitudeResult(TypedDict):
    path: str
    format: str
    source: str
    frame: Literal["ned", "enu"]
    t_s: _F64
    q: _F64
    heading_deg: _F64
    pitch_deg: _F64
    roll_deg: _F64
    bias_radps: _F64
    valid: npt.NDArray[np.bool_]
    gyro_noise: dict[str, Any]
    samples: int
    gravity_updates: int
    gravity_rejected: int
    mag_updates: int
    mag_rejected: int
    rest_updates: int
    bias_dps: tuple[float, float, float]
    time_errors: int
    warnings: list[str]

def attitude(
    path: _Path,
    weights: _Path | None = None,
    source: str | None = None,
    mounting: _Path | None = None,
    latitude: float | None = None,
    height: float = 0.0,
    declination: float = 0.0,
    mag_cal: _Path | None = None,
    frame: Literal["ned", "enu"] = "ned",
    noise: str | Sequence[float] | None = None,
    allan: _Path | None = None,
    acc_noise: float | None = None,
    mag_noise: float | None = None,
    scale_noise: float | None = None,
    calibration: _Path | None = None,
    format: str = "auto",
    rate: float = 0.0,
    csv_columns: str = "",
    csv_units: str = "",
    stim300_acc_range_g: int = 10,
    smooth: bool = False,
    smooth_window: float | None = None,
    set: dict[str, float] | None = None,
) -> AttitudeResult: ...

_CalibrationKind = Literal["accel", "gyro", "align", "mag", "latency", "thermal"]

class CalibrationPose(TypedDict):
    t0_s: float
    t1_s: float
    first: int
    last: int
    b1_up: tuple[float, float, float]

class CalibrateResult(TypedDict):
    path: str
    format: str
    calibration: dict[str, Any]
    json: str
    c_header: str
    report: str
    fits: dict[str, str]
    poses: list[CalibrationPose]
    plateaus: int | None
    frames: int
    rate_hz: float
    boards: int
    stim300: bool
    warnings: list[str]

def calibrate(
    kinds: Union[str, Sequence[_CalibrationKind]],
    path: _Path,
    out: _Path | None = None,
    in_: _Path | None = None,
    reference: str = "stim",
    latitude: float | None = None,
    height: float = 0.0,
    order: int = 1,
    mounting: _Path | None = None,
    header: _Path | None = None,
    rest_gyr: float = 0.3,
    rest_acc: float = 6.0,
    min_pose: float = 3.0,
    turntable: bool = False,
    rates: _Path | None = None,
    format: Literal["auto", "rimu", "stim300", "st-datalog", "csv", "rimu-csv"] = "auto",
    rate: float = 0.0,
    csv_columns: str = "",
    csv_units: str = "",
    stim300_acc_range_g: int = 10,
) -> CalibrateResult: ...
