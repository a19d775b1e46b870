"""The simulator's objects: scenario entries, where the camera sees them, how they are
drawn into the frames and listed in the ground truth."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.sim.camera import OBJECT_RIM, Panorama, SimCamera
from attention_bt.sim.world import (
    Bearing,
    MovingObject,
    ScenarioError,
    World,
    ground_truth,
    load_scenario,
    observe_objects,
    scenario_from_dict,
)

REPO = Path(__file__).resolve().parents[2]
CAMERA = AttentionConfig().camera_spec("RealSenseCamera")
HOME = Pose2D(0.0, 0.0, 0.0)


def rad(degrees: float) -> float:
    return math.radians(degrees)


def still(yaw_deg: float, pitch_deg: float = 0.0, **kw: object) -> MovingObject:
    path = (Bearing(0.0, rad(yaw_deg), rad(pitch_deg)),)
    return MovingObject("o1", path, **kw)  # type: ignore[arg-type]


# --- scenario entries ----------------------------------------------------------------


def test_the_shipped_moving_object_scenario_moves_its_disc_after_a_few_seconds() -> None:
    scenario = load_scenario(REPO / "scenarios" / "moving_object.yaml")
    assert scenario.people == () and scenario.repeat == 15.0
    (obj,) = scenario.objects
    assert obj.id == "o1" and obj.radius == pytest.approx(rad(4.0))
    assert not obj.moving(0.0) and not obj.moving(4.9) and obj.moving(5.1)
    assert math.degrees(obj.direction(0.0).yaw) == pytest.approx(-15.0)
    assert math.degrees(obj.direction(6.25).yaw) == pytest.approx(0.0)
    assert math.degrees(obj.direction(10.0).yaw) == pytest.approx(15.0)
    assert math.degrees(obj.direction(10.0).pitch) == pytest.approx(-6.0)
    assert not obj.moving(10.0) and obj.moving(13.0)


def test_an_object_entry_with_defaults() -> None:
    s = scenario_from_dict({"objects": [{"yaw_deg": 30}, {"yaw_deg": -10, "pitch_deg": 5}]}, "m")
    a, b = s.objects
    assert (a.id, b.id) == ("o1", "o2")
    assert a.path == (Bearing(0.0, rad(30.0), 0.0),)
    assert a.radius == pytest.approx(rad(4.0)) and a.colour == (255, 255, 255)
    assert (a.appear, a.leave) == (0.0, math.inf)
    d = b.direction(3.0)
    assert (d.yaw, d.pitch) == pytest.approx((rad(-10.0), rad(5.0)))
    assert not a.moving(1.0)


def test_a_path_takes_the_objects_direction_where_a_waypoint_leaves_it_out() -> None:
    data = {
        "objects": [
            {
                "id": "ball",
                "yaw_deg": 20,
                "pitch_deg": -5,
                "radius_deg": 2,
                "colour": [255, 0, 0],
                "path": [{"t": 0}, {"t": 3, "yaw_deg": 40}, {"t": 4, "pitch_deg": 5}],
                "appear": 1,
                "leave": 15,
            }
        ]
    }
    (obj,) = scenario_from_dict(data, "m").objects
    assert [(round(math.degrees(b.yaw)), round(math.degrees(b.pitch))) for b in obj.path] == [
        (20, -5),
        (40, -5),
        (20, 5),
    ]
    assert obj.colour == (255, 0, 0) and obj.radius == pytest.approx(rad(2.0))
    assert not obj.present(0.5) and obj.present(1.0) and not obj.present(15.0)
    assert not obj.moving(0.5) and obj.moving(1.5)  # moving once it is there
    assert math.degrees(obj.direction(1.5).yaw) == pytest.approx(30.0)


def test_yaw_is_interpolated_the_short_way_round() -> None:
    obj = MovingObject("o", (Bearing(0.0, rad(170.0), 0.0), Bearing(2.0, rad(-170.0), 0.0)))
    assert abs(math.degrees(obj.direction(1.0).yaw)) == pytest.approx(180.0)
    assert math.degrees(obj.direction(0.5).yaw) == pytest.approx(175.0)


@pytest.mark.parametrize(
    ("data", "field", "words"),
    [
        ({"objects": [{"pitch_deg": 3}]}, "objects[0].yaw_deg", "missing"),
        ({"objects": [{"yaw_deg": "left"}]}, "objects[0].yaw_deg", "number"),
        ({"objects": [{"yaw_deg": 0, "pitch_deg": 70}]}, "objects[0].pitch_deg", "60"),
        ({"objects": [{"yaw_deg": 0, "radius_deg": 0}]}, "objects[0].radius_deg", "30"),
        ({"objects": [{"yaw_deg": 0, "radius_deg": 31}]}, "objects[0].radius_deg", "30"),
        ({"objects": [{"yaw_deg": 0, "colour": [1, 2]}]}, "objects[0].colour", "[r, g, b]"),
        ({"objects": [{"yaw_deg": 0, "colour": [1, 2, 300]}]}, "objects[0].colour", "255"),
        ({"objects": [{"yaw_deg": 0, "leave": 0}]}, "objects[0].leave", "after"),
        ({"objects": [{"yaw_deg": 0, "speed": 3}]}, "objects[0].speed", "unknown"),
        ({"objects": [{"path": [{"t": 0}]}]}, "objects[0].path[0].yaw_deg", "missing"),
        ({"objects": [{"path": []}]}, "objects[0].path", "non-empty"),
        (
            {"objects": [{"path": [{"t": 2, "yaw_deg": 0}, {"t": 1, "yaw_deg": 9}]}]},
            "objects[0].path[1].t",
            "increase",
        ),
        ({"objects": [{"yaw_deg": 0}, {"id": "o1", "yaw_deg": 1}]}, "objects[1].id", "twice"),
        ({"objects": "a ball"}, "objects", "list"),
    ],
)
def test_a_malformed_object_names_the_field(data: object, field: str, words: str) -> None:
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data, "bad.yaml")
    assert err.value.field == field
    assert words in err.value.reason


# --- where the camera sees them -------------------------------------------------------


def test_an_object_is_seen_where_the_cameras_pixel_model_puts_it() -> None:
    head = HeadAngles(rad(10.0), rad(-5.0))
    pose = Pose2D(1.0, 2.0, rad(20.0))  # only the heading matters: it is far away
    (view,) = observe_objects([still(40.0, 3.0, radius=rad(5.0))], 0.0, head, pose, CAMERA)
    assert view.dyaw == pytest.approx(rad(10.0)) and view.dpitch == pytest.approx(rad(8.0))
    assert view.x_px == pytest.approx(CAMERA.column_of(rad(10.0)))
    assert view.y_px == pytest.approx(CAMERA.row_of(rad(8.0)))
    assert view.rx_px == pytest.approx(rad(5.0) / CAMERA.hfov * CAMERA.width)
    assert view.ry_px == pytest.approx(rad(5.0) / CAMERA.vfov * CAMERA.height)
    assert view.visible and not view.moving
    (behind,) = observe_objects([still(-150.0)], 0.0, head, pose, CAMERA)
    assert not behind.visible
    (aside,) = observe_objects([still(60.0)], 0.0, head, HOME, CAMERA)
    assert not aside.visible  # 50 deg off the axis: outside the 69.5 deg view


def test_only_present_objects_are_seen_and_the_world_folds_time() -> None:
    obj = MovingObject("o", (Bearing(0.0, 0.0, 0.0),), appear=2.0, leave=4.0)
    assert observe_objects([obj], 1.0, HeadAngles(0.0, 0.0), HOME, CAMERA) == []
    assert len(observe_objects([obj], 3.0, HeadAngles(0.0, 0.0), HOME, CAMERA)) == 1
    scenario = load_scenario(REPO / "scenarios" / "moving_object.yaml")
    world = World(scenario, CAMERA)
    (a,) = world.observe_objects(6.25, HeadAngles(0.0, 0.0), HOME)
    (b,) = world.observe_objects(21.25, HeadAngles(0.0, 0.0), HOME)  # one period later
    assert a.yaw == pytest.approx(b.yaw) and a.moving and b.moving


# --- drawn into the frames -------------------------------------------------------------


@pytest.fixture(scope="module")
def camera() -> SimCamera:
    return SimCamera(CAMERA, Panorama())


def test_the_camera_draws_an_object_as_a_disc_in_a_dark_rim(camera: SimCamera) -> None:
    head = HeadAngles(0.0, 0.0)
    views = observe_objects([still(10.0, 5.0, colour=(250, 10, 10))], 0.0, head, HOME, CAMERA)
    (view,) = views
    plain = camera.render(0.0, 0.0)
    drawn = camera.render(0.0, 0.0, (), views)
    cx, cy = round(view.x_px), round(view.y_px)
    assert tuple(drawn[cy, cx]) == (250, 10, 10)
    rim_x = round(view.x_px + (1.0 - OBJECT_RIM / 2.0) * view.rx_px)
    assert int(drawn[cy, rim_x].max()) <= 40  # the dark rim
    changed = np.any(drawn != plain, axis=2)
    ys, xs = np.nonzero(changed)
    assert xs.min() >= view.x_px - view.rx_px - 2 and xs.max() <= view.x_px + view.rx_px + 2
    assert ys.min() >= view.y_px - view.ry_px - 2 and ys.max() <= view.y_px + view.ry_px + 2
    behind = observe_objects([still(180.0)], 0.0, head, HOME, CAMERA)
    np.testing.assert_array_equal(camera.render(0.0, 0.0, (), behind), plain)


def test_a_moving_object_moves_in_the_frames(camera: SimCamera) -> None:
    scenario = load_scenario(REPO / "scenarios" / "moving_object.yaml")
    world = World(scenario, CAMERA)
    head = HeadAngles(0.0, rad(-8.0))
    plain = camera.render(0.0, head.pitch)
    columns = []
    for t in (5.0, 5.5, 6.0):
        views = world.observe_objects(t, head, HOME)
        frame = camera.render(0.0, head.pitch, (), views)
        white = np.all(frame >= 250, axis=2) & np.any(frame != plain, axis=2)
        columns.append(float(np.nonzero(white)[1].mean()))
    step = 6.0 * CAMERA.width / math.degrees(CAMERA.hfov)  # 12 deg/s for 0.5 s, in pixels
    assert columns[0] - columns[1] == pytest.approx(step, abs=3.0)  # moving left
    assert columns[1] - columns[2] == pytest.approx(step, abs=3.0)


# --- ground truth ----------------------------------------------------------------------


def test_the_ground_truth_lists_the_objects() -> None:
    head = HeadAngles(rad(5.0), rad(-6.0))
    obj = MovingObject("o1", (Bearing(0.0, rad(10.0), rad(-6.0)), Bearing(2.0, rad(30.0), 0.0)))
    objects = observe_objects([obj], 1.0, head, HOME, CAMERA)
    record = json.loads(json.dumps(ground_truth(1.0, 1.0, head, HOME, [], objects=objects)))
    (entry,) = record["objects"]
    assert entry["id"] == "o1" and entry["moving"] is True and entry["visible"] is True
    assert entry["yaw_deg"] == pytest.approx(20.0) and entry["pitch_deg"] == pytest.approx(-3.0)
    assert entry["camera_yaw_deg"] == pytest.approx(15.0)
    assert entry["camera_pitch_deg"] == pytest.approx(3.0)
    assert entry["radius_deg"] == pytest.approx(4.0)
    assert ground_truth(1.0, 1.0, head, HOME, [])["objects"] == []
