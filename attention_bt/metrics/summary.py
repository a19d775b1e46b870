"""The report: every metric over the runs that feed it, against its target, as rows of
a table (:func:`format_table`) and one JSON object (:func:`summarise`).

The only module here that imports the others; none imports it.
"""

from __future__ import annotations

import math
import statistics
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from attention_bt.metrics.engagement import engaged_share, glances
from attention_bt.metrics.motion import (
    counter_delta,
    head_motion,
    peak_jerk_ratio,
    run_minutes,
    velocity_steps,
)
from attention_bt.metrics.pursuit import pursuit_samples, pursuit_stalls
from attention_bt.metrics.scanning import (
    distinct_directions,
    first_fixation_on,
    fixations,
    revisits,
)
from attention_bt.metrics.search import location_aims, seek_result
from attention_bt.metrics.social import (
    OrientEvent,
    dwells,
    gaze_shifts,
    orient_events,
    settled_aims,
    social_shares,
)
from attention_bt.metrics.stimulus import motion_stimulus
from attention_bt.metrics.trace import WARMUP_S, Dense, Trace, dense_view

MOTION_VIEW_DEG = (28.0, 16.0)
"""A start of motion counts when the object is this near the image's centre (yaw,
pitch half-widths, deg): the 69.5 x 42.5 deg view less its edges, where scanning never
looks (as ``tests/ros/test_motion_stimulus.py``)."""


@dataclass(frozen=True)
class Row:
    """One line of the report: a metric, its measured value, its target, how it fares."""

    key: str
    label: str
    value: float | None
    unit: str
    target: str
    ok: bool | None  # None: no target
    miss: str = ""
    detail: str = ""


def _fmt(value: float | None, unit: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a" if value is None else "inf"
    if unit == "%":
        return f"{100.0 * value:.1f} %"
    if unit in ("s", "deg"):
        return f"{value:.2f} {unit}"
    if unit == "":
        return f"{value:g}"
    return f"{value:.1f} {unit}"


def _limit(limit: float, unit: str) -> str:
    """A target's bound as the table shows it (a share in percent)."""
    return f"{100.0 * limit:g} %" if unit == "%" else f"{limit:g} {unit}"


def _at_most(
    key: str,
    label: str,
    value: float | None,
    limit: float,
    unit: str,
    detail: str,
    *,
    strict: bool = False,
) -> Row:
    """The row of a metric whose target is ``value <= limit`` (infinite: "never");
    ``strict``: ``value < limit``."""
    ok, miss = True, ""
    if value is None or not math.isfinite(value):
        ok, miss = False, "not measured / never happened"
    elif value > limit or (strict and value == limit):
        ok, miss = False, f"{_fmt(value - limit, unit)} over"
    target = f"{'<' if strict else '<='} {_limit(limit, unit)}"
    return Row(key, label, value, unit, target, ok, miss, detail)


def _none_of(key: str, label: str, count: int | None, what: str, detail: str = "") -> Row:
    """The row of a count whose target is none (None: not measured)."""
    if count is None:
        return Row(key, label, None, "", "0", False, "not measured", detail)
    miss = "" if count == 0 else f"{count} {what}"
    return Row(key, label, float(count), "", "0", count == 0, miss, detail)


def _at_least(
    key: str,
    label: str,
    value: float | None,
    limit: float,
    unit: str,
    detail: str,
    *,
    suffix: str = "",
) -> Row:
    """The row of a metric whose target is ``value >= limit``; ``suffix`` follows the
    target in the table (" each")."""
    ok, miss = True, ""
    if value is None or not math.isfinite(value):
        ok, miss = False, "not measured"
    elif value < limit:
        gap = f"{100.0 * (limit - value):.1f} points" if unit == "%" else _fmt(limit - value, unit)
        ok, miss = False, f"{gap} short"
    target = f">= {_limit(limit, unit)}{suffix}"
    return Row(key, label, value, unit, target, ok, miss, detail)


def _median(values: Iterable[float]) -> float | None:
    vals = list(values)
    return float(statistics.median(vals)) if vals else None


def _p(values: Sequence[float], q: float) -> float | None:
    """Nearest-rank percentile (infinite values allowed: "never")."""
    if not len(values):
        return None
    ranked = sorted(values)
    k = min(len(ranked) - 1, max(0, math.ceil(q / 100.0 * len(ranked)) - 1))
    return float(ranked[k])


def _orient_row(
    key: str,
    label: str,
    runs: Sequence[Trace],
    dense_cache: Mapping[int, Dense],
    half_hfov_deg: float,
    limit: float,
    *,
    strict: bool = False,
) -> tuple[Row, list[OrientEvent]]:
    """Time to orient to a new voice over ``runs`` (median, never oriented infinite)
    and the onsets it was made of."""
    events: list[OrientEvent] = []
    for tr in runs:
        events.extend(orient_events(tr, dense_cache[id(tr)], half_hfov_deg=half_hfov_deg))
    lat = [e.latency if e.latency is not None else math.inf for e in events]
    orient = _median(lat) if lat else None
    inview = [x for x, e in zip(lat, events, strict=True) if e.in_view]
    outview = [x for x, e in zip(lat, events, strict=True) if not e.in_view]
    blocked = [x for x, e in zip(lat, events, strict=True) if not e.in_view and e.face_in_view]
    missed = sum(1 for x in lat if not math.isfinite(x))
    react = [e.reaction for e in events if e.in_view and e.reaction is not None]
    travel = [
        e.latency - e.reaction
        for e in events
        if e.in_view and e.reaction is not None and e.latency is not None
    ]
    detail = (
        f"{len(events)} onsets; p90 {_fmt(_p(lat, 90), 's')}; {missed} never oriented; "
        f"in view median {_fmt(_median(inview), 's')} (n={len(inview)}: reaction "
        f"{_fmt(_median(react), 's')} + travel {_fmt(_median(travel), 's')}), "
        f"out of view {_fmt(_median(outview), 's')} (n={len(outview)}, "
        f"{len(blocked)} with another face in view)"
    )
    return _at_most(key, label, orient, limit, "s", detail, strict=strict), events


def _on_face_row(key: str, label: str, runs: Sequence[Trace], limit: float) -> Row:
    """The share of social time aimed at a face over ``runs``, pooled."""
    total = on = off_moving = off_still = present = present_on = 0.0
    per_run: list[str] = []
    for tr in runs:
        s = social_shares(tr)
        total += s.social_s
        on += s.on_face_s
        off_moving += s.off_moving_s
        off_still += s.off_still_s
        per_run.append(f"{tr.name} {100 * s.on_face:.0f} %")
        anyone = social_shares(tr, stimulus_only=False)
        present += anyone.social_s
        present_on += anyone.on_face_s
    share = on / total if total > 0 else None
    present_share = present_on / present if present > 0 else None
    return _at_least(
        key,
        label,
        share,
        limit,
        "%",
        f"{total:.0f} s with someone to attend (with anyone present, perceivable "
        f"or not: {present:.0f} s, {_fmt(present_share, '%')} on a face); "
        f"off a face {off_moving:.1f} s turning, "
        f"{off_still:.1f} s at rest; " + ", ".join(per_run),
    )


@dataclass
class Summary:
    rows: list[Row]
    json: dict[str, float | int | None]
    details: dict[str, Any]


@dataclass
class _Runs:
    """What every section of :func:`summarise` reads (the traces, their dense views,
    the parameters) and what each adds to (the rows and the details)."""

    traces: Sequence[Trace]
    inhibition_window_s: float
    half_hfov_deg: float
    peak_velocity: float
    rows: list[Row] = field(default_factory=list)
    details: dict[str, Any] = field(default_factory=dict)
    dense_cache: dict[int, Dense] = field(init=False)

    def __post_init__(self) -> None:
        self.dense_cache = {id(tr): dense_view(tr) for tr in self.traces}

    def by_role(self, role: str) -> list[Trace]:
        return [tr for tr in self.traces if role in tr.roles]

    @property
    def social(self) -> list[Trace]:
        return self.by_role("social")


def summarise(
    traces: Sequence[Trace],
    *,
    inhibition_window_s: float = 10.0,
    half_hfov_deg: float = 34.75,
    peak_velocity: float = math.radians(200.0),
) -> Summary:
    """Every metric over the runs that feed it, the report rows and the JSON object.

    ``peak_velocity`` (rad/s) is the node's configured peak head velocity, which the
    single smooth move of ``peak_jerk_ratio`` is planned with."""
    runs = _Runs(traces, inhibition_window_s, half_hfov_deg, peak_velocity)
    for section in SECTIONS:
        section(runs)
    return Summary(runs.rows, _json(runs.rows), runs.details)


def _orient_and_faces(runs: _Runs) -> None:
    """The rows of orienting to a voice, time on faces (D5.3's policy for voices from outside)."""
    rows = runs.rows
    details = runs.details
    dense_cache = runs.dense_cache
    by_role = runs.by_role
    social = runs.social
    half_hfov_deg = runs.half_hfov_deg
    row, events = _orient_row(
        "orient_voice_s",
        "time to orient to a new voice (median)",
        by_role("orient"),
        dense_cache,
        half_hfov_deg,
        0.8,
    )
    rows.append(row)
    details["orient_events"] = [e.__dict__ for e in events]
    rows.append(
        _on_face_row(
            "social_on_face_share", "social time aimed within 5 deg of a face", social, 0.90
        )
    )

    persons = by_role("persons")
    pooled: dict[str, float] = {}
    ptotal = 0.0
    for tr in persons:
        s = social_shares(tr)
        ptotal += s.social_s
        for pid, sec in s.per_person_s.items():
            pooled[pid] = pooled.get(pid, 0.0) + sec
    per = {pid: sec / ptotal for pid, sec in sorted(pooled.items())} if ptotal > 0 else {}
    min_share = min(per.values()) if per else None
    rows.append(
        _at_least(
            "min_person_share",
            "least-attended of three people (share of social time)",
            min_share,
            0.15,
            "%",
            ", ".join(f"person {k}: {100 * v:.0f} %" for k, v in per.items()),
            suffix=" each",
        )
    )
    details["person_shares"] = per
    all_dwells = [d for tr in persons for d in dwells(tr)]
    secs = [d.seconds for d in all_dwells]
    med = _median(secs)
    ok = med is not None and 1.0 <= med <= 4.0
    miss = ""
    if med is not None and med < 1.0:
        miss = f"{1.0 - med:.2f} s under"
    elif med is not None and med > 4.0:
        miss = f"{med - 4.0:.2f} s over"
    elif med is None:
        miss = "no complete dwell"
    rows.append(
        Row(
            "median_dwell_s",
            "median dwell on a face (three people)",
            med,
            "s",
            "1-4 s",
            ok,
            miss,
            f"{len(secs)} dwells; p10 {_fmt(_p(secs, 10), 's')}, p90 {_fmt(_p(secs, 90), 's')}",
        )
    )
    details["dwells"] = [d.__dict__ for d in all_dwells]


def _seeking(runs: _Runs) -> None:
    """The rows of seeking."""
    rows = runs.rows
    details = runs.details
    by_role = runs.by_role
    found = [seek_result(tr) for tr in by_role("seek_found")]
    good = [r for r in found if r.outcome == 2 and r.confirmed]
    rate = len(good) / len(found) if found else None
    ok = rate is not None and rate >= 1.0
    gaze_s = [r.seconds for r in good if r.seconds is not None]
    rows.append(
        Row(
            "seek_success_rate",
            "seek success, someone looking at the robot",
            rate,
            "%",
            "100 %",
            ok,
            "" if ok else f"{len(found) - len(good)} of {len(found)} failed",
            f"time to mutual gaze median {_fmt(_median(gaze_s), 's')}, "
            f"max {_fmt(max(gaze_s) if gaze_s else None, 's')}",
        )
    )
    details["seek_found"] = [r.__dict__ for r in found]
    none = [seek_result(tr) for tr in by_role("seek_none")]
    fail_times = [
        r.seconds if (r.outcome == 3 and r.seconds is not None) else math.inf for r in none
    ]
    worst = max(fail_times) if fail_times else None
    rows.append(
        _at_most(
            "seek_fail_report_s",
            "time to report failure, nobody there (worst)",
            worst,
            90.0,
            "s",
            f"{len(none)} runs; false 'found': {sum(1 for r in none if r.outcome == 2)}",
        )
    )
    details["seek_none"] = [r.__dict__ for r in none]


def _location(runs: _Runs) -> None:
    """The rows of location."""
    rows = runs.rows
    details = runs.details
    by_role = runs.by_role
    aims = [a for tr in by_role("location") for a in location_aims(tr)]
    errs = [a.error_deg for a in aims if math.isfinite(a.error_deg)]
    worst_err = max(errs) if errs else None
    rows.append(
        _at_most(
            "location_error_deg",
            "location aim error, settled (worst point)",
            worst_err,
            1.0,
            "deg",
            f"{len(aims)} points; median {_fmt(_median(errs), 'deg')}; settle median "
            f"{_fmt(_median(a.settle_s for a in aims if a.settle_s is not None), 's')}",
        )
    )
    details["location"] = [a.__dict__ for a in aims]


def _scanning(runs: _Runs) -> None:
    """The rows of scanning."""
    rows = runs.rows
    dense_cache = runs.dense_cache
    by_role = runs.by_role
    inhibition_window_s = runs.inhibition_window_s
    rates: list[float] = []
    n_rev = 0
    n_fix = 0
    fix_s: list[float] = []
    for tr in by_role("scan"):
        d = dense_cache[id(tr)]
        lo, hi = tr.window or (tr.start + WARMUP_S, tr.end)
        lo = max(lo, tr.start + WARMUP_S)
        sel = (d.t >= lo) & (d.t <= hi)
        fx = fixations(d.t[sel], d.world_yaw_deg[sel], d.world_pitch_deg[sel])
        n_fix += len(fx)
        fix_s.extend(f.seconds for f in fx)
        rates.append(distinct_directions(fx) / max((hi - lo) / 60.0, 1e-9))
        # returns within the window, to fixations chosen at any time of the run
        run = (d.t >= tr.start) & (d.t <= hi)
        fx_run = fixations(d.t[run], d.world_yaw_deg[run], d.world_pitch_deg[run])
        n_rev += len(revisits(fx_run, window_s=inhibition_window_s, since=lo))
    scan_rate = _median(rates)
    rows.append(
        _at_least(
            "scan_directions_per_min",
            "scanning: distinct directions a minute",
            scan_rate,
            8.0,
            "/min",
            f"{n_fix} fixations, median {_fmt(_median(fix_s), 's')}",
        )
    )
    ok = n_rev == 0 if rates else False
    rows.append(
        Row(
            "scan_revisits",
            f"scanning: revisits inside {inhibition_window_s:g} s",
            float(n_rev) if rates else None,
            "",
            "0",
            ok,
            "" if ok else f"{n_rev} revisits",
        )
    )
    appear: list[float] = []
    never = 0
    for tr in by_role("face_appears"):
        d = dense_cache[id(tr)]
        lo, hi = tr.window or (tr.start, tr.end)
        sel = d.t >= hi - 0.5
        fx = fixations(d.t[sel], d.world_yaw_deg[sel], d.world_pitch_deg[sel])
        for pid, when in tr.appear.items():
            if when < hi - 0.5:
                continue
            got = first_fixation_on(d, fx, pid, when)
            if got is None:
                never += 1
            else:
                appear.append(got)
    rows.append(
        Row(
            "scan_first_face_s",
            "scanning: time to first fixate a face that appears",
            _median(appear),
            "s",
            "(none)",
            None,
            "",
            f"{len(appear)} faces; max {_fmt(max(appear) if appear else None, 's')}; "
            f"{never} never fixated",
        )
    )


def _head_motion(runs: _Runs) -> None:
    """The rows of head motion, violations, base."""
    rows = runs.rows
    details = runs.details
    traces = runs.traces
    peak_velocity = runs.peak_velocity
    motions = [head_motion(tr.joints) for tr in traces]
    peak_v = max((m.peak_velocity_deg_s for m in motions), default=None)
    peak_j = max((m.peak_jerk_deg_s3 for m in motions), default=None)
    p99_j = _median(m.p99_jerk_deg_s3 for m in motions)
    rows.append(
        Row(
            "head_peak_velocity_deg_s",
            "head peak velocity (any joint, any run)",
            peak_v,
            "deg/s",
            "(none; setting 200, joint limit 420)",
            None,
        )
    )
    worst_jerk = max(
        ((m.peak_jerk_deg_s3, tr.name) for m, tr in zip(motions, traces, strict=True)),
        default=None,
    )
    rows.append(
        Row(
            "peak_jerk_dps3",
            "head peak jerk (any joint, any run)",
            peak_j,
            "deg/s^3",
            "(none)",
            None,
            "",
            f"p99 while moving, median over runs {_fmt(p99_j, 'deg/s^3')}"
            + (f"; peak in {worst_jerk[1]}" if worst_jerk else ""),
        )
    )
    ratios = [
        (r, tr.name)
        for tr in traces
        if (r := peak_jerk_ratio(tr.joints, peak_velocity)) is not None
    ]
    worst_ratio = max(ratios, key=lambda x: x[0].ratio, default=None)
    over = sorted(((r.ratio, name) for r, name in ratios if r.ratio > 1.5), reverse=True)
    rows.append(
        _at_most(
            "peak_jerk_ratio",
            "peak jerk over the jerkiest single smooth move up to the run's largest (worst)",
            worst_ratio[0].ratio if worst_ratio else None,
            1.5,
            "",
            (
                f"worst {worst_ratio[1]}: {_fmt(worst_ratio[0].peak_jerk_deg_s3, 'deg/s^3')} "
                f"vs {_fmt(worst_ratio[0].reference_deg_s3, 'deg/s^3')} for a "
                f"{worst_ratio[0].reference_amplitude_deg:.0f} deg move (largest "
                f"{worst_ratio[0].amplitude_deg:.1f} deg); "
                f"{len(over)} of {len(ratios)} runs over 1.5"
                + (": " + ", ".join(f"{n} {x:.2f}" for x, n in over[:6]) if over else "")
            )
            if worst_ratio
            else "",
        )
    )
    worst_largest = max(ratios, key=lambda x: x[0].ratio_at_largest, default=None)
    rows.append(
        Row(
            "peak_jerk_ratio_at_largest",
            "peak jerk over the smooth move of the run's largest amplitude (worst)",
            worst_largest[0].ratio_at_largest if worst_largest else None,
            "",
            "(none)",
            None,
            "",
            (
                f"worst {worst_largest[1]}: {worst_largest[0].amplitude_deg:.1f} deg, "
                f"{_fmt(worst_largest[0].largest_deg_s3, 'deg/s^3')}; larger moves jerk "
                "less at a fixed peak velocity, so this reads high in runs with a long turn"
            )
            if worst_largest
            else "",
        )
    )
    details["jerk_ratios"] = [{"run": name, **r.__dict__, "ratio": r.ratio} for r, name in ratios]
    steps = {tr.name: velocity_steps(tr.joints) for tr in traces}
    n_steps = sum(len(v) for v in steps.values())
    biggest = max(
        ((abs(s.after - s.before), name, s) for name, v in steps.items() for s in v),
        default=None,
        key=lambda x: x[0],
    )
    rows.append(
        Row(
            "velocity_steps",
            "head velocity steps beyond the acceleration ceiling (all runs)",
            float(n_steps),
            "",
            "0",
            n_steps == 0,
            "" if n_steps == 0 else f"{n_steps} steps",
            ", ".join(f"{name} {len(v)}" for name, v in steps.items() if v)
            + (
                f"; largest {biggest[2].before:.0f} -> {biggest[2].after:.0f} deg/s "
                f"({biggest[2].joint}) in {biggest[1]} at "
                f"{biggest[2].t - _start_of(traces, biggest[1]):.2f} s"
                if biggest
                else ""
            ),
        )
    )
    details["velocity_steps"] = {name: [s.__dict__ for s in v] for name, v in steps.items() if v}


def _gaze_shifts(runs: _Runs) -> None:
    """The rows of gaze shifts onto faces and the aim once settled (social runs)."""
    rows = runs.rows
    details = runs.details
    dense_cache = runs.dense_cache
    by_role = runs.by_role
    traces = runs.traces
    shifts = [
        (tr.name, g) for tr in by_role("shifts") for g in gaze_shifts(tr, dense_cache[id(tr)])
    ]
    most = max((g.reversals for _, g in shifts), default=None)
    by_count: dict[int, int] = {}
    for _, g in shifts:
        by_count[g.reversals] = by_count.get(g.reversals, 0) + 1
    overshot = [g for _, g in shifts if g.overshoot_deg > 1.0]
    rows.append(
        _at_most(
            "reversals_per_shift",
            "head yaw reversals in a gaze shift onto a face (most)",
            float(most) if most is not None else None,
            1.0,
            "",
            f"{len(shifts)} shifts; "
            + ", ".join(f"{n} with {k}" for k, n in sorted(by_count.items()))
            + f"; {len(overshot)} went more than 1 deg past the face they ended on (max "
            + f"{_fmt(max((g.overshoot_deg for g in overshot), default=None), 'deg')})"
            + "".join(
                f"; {name} at {g.start - _start_of(traces, name):.2f} s: {g.reversals}"
                for name, g in sorted(shifts, key=lambda x: -x[1].reversals)[:5]
                if g.reversals > 1
            ),
        )
    )
    judged = [(name, g) for name, g in shifts if g.choice_changes is not None]
    changes = max((g.choice_changes or 0 for _, g in judged), default=None)
    rows.append(
        _at_most(
            "choice_changes_per_shift",
            "changes of target (a goal elsewhere) in a gaze shift onto a face (most)",
            float(changes) if changes is not None else None,
            1.0,
            "",
            f"{len(judged)} shifts with their goals recorded; "
            + ", ".join(
                f"{n} with {k}"
                for k, n in sorted(Counter(g.choice_changes for _, g in judged).items())
            )
            + "".join(
                f"; {name} at {g.start - _start_of(traces, name):.2f} s: {g.choice_changes}"
                for name, g in sorted(judged, key=lambda x: -(x[1].choice_changes or 0))[:5]
                if (g.choice_changes or 0) > 1
            ),
        )
    )
    details["gaze_shifts"] = [{"run": name, **g.__dict__} for name, g in shifts]
    face_aims = [
        (tr.name, a) for tr in by_role("shifts") for a in settled_aims(tr, dense_cache[id(tr)])
    ]
    settled = [a.off_deg for _, a in face_aims]
    rows.append(
        _at_most(
            "settled_aim_deg",
            "aim at a face at the end of a fixation on it (median)",
            _median(settled),
            2.0,
            "deg",
            f"{len(settled)} fixations on a face; p90 {_fmt(_p(settled, 90), 'deg')}, "
            f"max {_fmt(max(settled) if settled else None, 'deg')}",
        )
    )
    rows.append(
        Row(
            "settled_aim_p90_deg",
            "... its 90th percentile",
            _p(settled, 90),
            "deg",
            "(none)",
            None,
        )
    )
    details["settled_aims"] = [{"run": name, **a.__dict__} for name, a in face_aims]


def _pursuit(runs: _Runs) -> None:
    """The rows of pursuit of a walking person."""
    rows = runs.rows
    details = runs.details
    by_role = runs.by_role
    traces = runs.traces
    chase = [(tr.name, s) for tr in by_role("pursuit") for s in pursuit_samples(tr)]
    lags = [s.off_deg for _, s in chase]
    behind = [s.behind_deg for _, s in chase]
    rows.append(
        _at_most(
            "pursuit_lag_deg",
            "aim at a walking person's face while they walk steadily (median)",
            _median(lags),
            5.0,
            "deg",
            f"{len(lags)} samples; p90 {_fmt(_p(lags, 90), 'deg')}; horizontal, positive "
            f"behind them: median {_fmt(_median(behind), 'deg')}",
        )
    )
    rows.append(
        Row(
            "pursuit_lag_p90_deg",
            "... its 90th percentile",
            _p(lags, 90),
            "deg",
            "(none)",
            None,
        )
    )
    details["pursuit"] = [{"run": name, **s.__dict__} for name, s in chase]
    pursuers = list(by_role("pursuit"))
    stalls = [(tr.name, st) for tr in pursuers for st in pursuit_stalls(tr)]
    rows.append(
        _none_of(
            "pursuit_stalls",
            "the head stopped (under 10 % of a walker's speed) while they walked in view",
            len(stalls) if pursuers else None,
            "stalls",
            f"{len(pursuers)} pursuit runs"
            + "".join(
                f"; {name} at {st.t - _start_of(traces, name):.1f} s for {st.duration_s:.1f} s"
                for name, st in stalls[:5]
            ),
        )
    )
    details["pursuit_stalls"] = [{"run": name, **st.__dict__} for name, st in stalls]

    lim = sum(counter_delta(tr, "head_goals", "limit_violations") for tr in traces)
    vel = sum(counter_delta(tr, "head_goals", "velocity_violations") for tr in traces)
    goals = sum(counter_delta(tr, "head_goals", "goals") for tr in traces)
    rows.append(
        Row(
            "limit_violations",
            "joint-limit + velocity-limit violations (all runs)",
            float(lim + vel),
            "",
            "0",
            lim + vel == 0,
            "" if lim + vel == 0 else f"{lim + vel} violations",
            f"joint-limit {lim}, velocity-limit {vel}, of {goals} head goals",
        )
    )
    base_rates: dict[str, list[float]] = {}
    social_rates: list[float] = []
    for tr in traces:
        n = counter_delta(tr, "base_commands", "commands")
        base_rates.setdefault(tr.name.split("/")[0], []).append(n / run_minutes(tr))
        if "social" in tr.roles:
            social_rates.append(n / run_minutes(tr))
    social_base = _median(social_rates)
    rows.append(
        Row(
            "base_rotations_per_min",
            "base rotations a minute (social runs: three people, voices aside)",
            social_base,
            "/min",
            "(none)",
            None,
            "",
            ", ".join(f"{m} {_fmt(_median(v), '/min')}" for m, v in sorted(base_rates.items())),
        )
    )


def _engagement(runs: _Runs) -> None:
    """The rows of engagement modes (engagementMode full, semi)."""
    rows = runs.rows
    details = runs.details
    by_role = runs.by_role
    full = [(tr, engaged_share(tr)) for tr in by_role("engaged_full")]
    full_s = sum(e.present_s for _, e in full)
    on_engaged = sum(e.on_s for _, e in full)
    rows.append(
        _at_least(
            "fully_engaged_share",
            "fully engaged: time on the engaged person, two others talking",
            on_engaged / full_s if full_s > 0 else None,
            0.95,
            "%",
            f"{full_s:.0f} s; on another face {sum(e.others_s for _, e in full):.1f} s; "
            + ", ".join(f"{tr.name} {100 * e.share:.0f} % on person {e.person}" for tr, e in full),
        )
    )
    semi = [(tr.name, g) for tr in by_role("glances") for g in glances(tr)]
    glanced_at = [g for _, g in semi if g.glanced is not None]
    returns = [g.returned if g.returned is not None else math.inf for g in glanced_at]
    rows.append(
        _at_most(
            "glance_return_s",
            "semi-engaged: new voice to back on the engaged person after a glance (median)",
            _median(returns),
            2.0,
            "s",
            f"{len(semi)} voices, {len(glanced_at)} glanced at (onset to glance median "
            f"{_fmt(_median(g.glanced for g in glanced_at if g.glanced is not None), 's')}); "
            f"return p90 {_fmt(_p(returns, 90), 's')}; "
            f"{sum(1 for x in returns if not math.isfinite(x))} not back before the next voice",
        )
    )
    rows.append(
        _none_of(
            "glances_missed",
            "semi-engaged: new voices not glanced at",
            len(semi) - len(glanced_at) if by_role("glances") else None,
            "voices",
        )
    )
    details["glances"] = [{"run": name, **g.__dict__} for name, g in semi]


def _orient_policy(runs: _Runs) -> None:
    """The rows of voices from outside the view, policy voiceOutsideView orient."""
    rows = runs.rows
    details = runs.details
    dense_cache = runs.dense_cache
    by_role = runs.by_role
    half_hfov_deg = runs.half_hfov_deg
    policy = by_role("orient_policy")
    row, events = _orient_row(
        "orient_voice_s_orient_policy",
        "orient policy: time to orient to a new voice (median)",
        policy,
        dense_cache,
        half_hfov_deg,
        1.0,
        strict=True,
    )
    rows.append(row)
    details["orient_events_orient_policy"] = [e.__dict__ for e in events]
    rows.append(
        _none_of(
            "voices_unanswered_orient_policy",
            "orient policy: voices never oriented to",
            sum(1 for e in events if e.latency is None) if policy else None,
            "voices",
            f"of {len(events)} onsets",
        )
    )
    rows.append(
        _on_face_row(
            "social_on_face_share_orient_policy",
            "orient policy: social time aimed within 5 deg of a face",
            policy,
            0.85,
        )
    )


def _motion_stimulus(runs: _Runs) -> None:
    """The rows of motion as a stimulus (scanning)."""
    rows = runs.rows
    details = runs.details
    by_role = runs.by_role
    moved = [(tr.name, motion_stimulus(tr, view_deg=MOTION_VIEW_DEG)) for tr in by_role("motion")]
    reached = [x for _, m in moved for x in m.latencies]
    rows.append(
        _at_most(
            "motion_fixation_s",
            "motion: start of motion to the camera on the object (median)",
            _median(reached),
            1.0,
            "s",
            f"{sum(m.starts for _, m in moved)} starts counted, "
            f"{sum(m.missed for _, m in moved)} not reached within 3 s; left out: "
            f"{sum(m.out_of_view for _, m in moved)} out of view, "
            f"{sum(m.already_on for _, m in moved)} already looked at; "
            f"max {_fmt(max(reached) if reached else None, 's')}",
        )
    )
    chosen = [m.motion_fixations for _, m in moved if m.motion_fixations is not None]
    selfish = [m.self_motion_fixations for _, m in moved if m.self_motion_fixations is not None]
    rows.append(
        _none_of(
            "self_motion_fixations",
            "motion: goals chosen on motion that was not there",
            sum(selfish) if selfish else None,
            "goals",
            f"of {sum(chosen)} goals chosen on motion" if chosen else "no tree snapshots",
        )
    )
    details["motion"] = [{"run": name, **m.__dict__} for name, m in moved]


def _look_at(runs: _Runs) -> None:
    """The rows of look at a point in any frame (/overtAttention/look_at)."""
    rows = runs.rows
    details = runs.details
    by_role = runs.by_role
    looks = [a for tr in by_role("look_at") for a in location_aims(tr, mode="look_at")]
    look_errs = [a.error_deg for a in looks if math.isfinite(a.error_deg)]
    rows.append(
        _at_most(
            "look_at_error_deg",
            "look_at: aim error at a point, settled (worst point)",
            max(look_errs) if look_errs else None,
            1.0,
            "deg",
            f"{len(looks)} points; median {_fmt(_median(look_errs), 'deg')}; settle median "
            f"{_fmt(_median(a.settle_s for a in looks if a.settle_s is not None), 's')}",
        )
    )
    details["look_at"] = [a.__dict__ for a in looks]


SECTIONS = (
    _orient_and_faces,
    _seeking,
    _location,
    _scanning,
    _head_motion,
    _gaze_shifts,
    _pursuit,
    _engagement,
    _orient_policy,
    _motion_stimulus,
    _look_at,
)
"""The report's sections, in the order of its rows."""


def _json(rows: Sequence[Row]) -> dict[str, float | int | None]:
    """The JSON object of a summary: each figure rounded, counts as integers."""
    json_keys = (
        "orient_voice_s",
        "social_on_face_share",
        "min_person_share",
        "median_dwell_s",
        "seek_success_rate",
        "seek_fail_report_s",
        "location_error_deg",
        "scan_directions_per_min",
        "scan_revisits",
        "limit_violations",
        "peak_jerk_dps3",
        "peak_jerk_ratio",
        "peak_jerk_ratio_at_largest",
        "velocity_steps",
        "pursuit_lag_deg",
        "pursuit_lag_p90_deg",
        "pursuit_stalls",
        "reversals_per_shift",
        "choice_changes_per_shift",
        "settled_aim_deg",
        "settled_aim_p90_deg",
        "fully_engaged_share",
        "glance_return_s",
        "glances_missed",
        "orient_voice_s_orient_policy",
        "voices_unanswered_orient_policy",
        "social_on_face_share_orient_policy",
        "motion_fixation_s",
        "self_motion_fixations",
        "look_at_error_deg",
    )
    counts = (
        "scan_revisits",
        "limit_violations",
        "velocity_steps",
        "pursuit_stalls",
        "reversals_per_shift",
        "choice_changes_per_shift",
        "glances_missed",
        "voices_unanswered_orient_policy",
        "self_motion_fixations",
    )
    values = {r.key: r.value for r in rows}
    out: dict[str, float | int | None] = {}
    for k in json_keys:
        v = values.get(k)
        if v is None or not math.isfinite(v):
            out[k] = None
        elif k in counts:
            out[k] = int(v)
        elif k == "peak_jerk_dps3":
            out[k] = round(float(v))
        else:
            out[k] = round(float(v), 4)
    return out


def _start_of(traces: Sequence[Trace], name: str) -> float:
    """The mode request's time in the run called ``name`` (0 if none is)."""
    return next((tr.start for tr in traces if tr.name == name), 0.0)


def format_table(rows: Sequence[Row]) -> str:
    """The report as an aligned text (and Markdown) table."""
    head = ("metric", "measured", "target", "verdict")
    lines = [head]
    for r in rows:
        verdict = "-" if r.ok is None else ("ok" if r.ok else f"MISS ({r.miss})")
        lines.append((r.label, _fmt(r.value, r.unit), r.target, verdict))
    widths = [max(len(x[i]) for x in lines) for i in range(4)]
    out = [
        "| " + " | ".join(c.ljust(w) for c, w in zip(line, widths, strict=True)) + " |"
        for line in lines
    ]
    out.insert(1, "|" + "|".join("-" * (w + 2) for w in widths) + "|")
    return "\n".join(out)
