"""Registration of detected landmarks to the composite of the other faces, on rendered built-in
faces whose true landmarks are known (no detector needed)."""

import numpy as np
import pytest

from coremorph.faces.landmarks import register as landmark_register

from coremorph.faces import rendered as rendered_faces


@pytest.fixture(scope="module")
def photos():
    return rendered_faces.test_photos(12, size=256, first_seed=100)


def errors(points, photos):
    return np.concatenate([rendered_faces.point_errors(p, ph.points) for p, ph in zip(points, photos)])


def jittered(photos, seed=5, spread=0.04):
    rng = np.random.default_rng(seed)
    return [p.points + rng.normal(0, spread * landmark_register.pupil_distance(p.points), p.points.shape) for p in photos]


def test_scattered_points_move_towards_the_features_of_the_others(photos):
    scattered = jittered(photos)
    moved = landmark_register.register_to_group([p.image for p in photos], scattered)
    assert np.median(errors(moved, photos)) <= 0.95 * np.median(errors(scattered, photos))


def test_true_points_stay_near_the_truth_and_fixed_faces_do_not_move(photos):
    truth = [p.points for p in photos]
    moved = landmark_register.register_to_group([p.image for p in photos], truth)
    assert np.median(errors(moved, photos)) < 2.0
    flags = [k % 2 == 0 for k in range(len(photos))]
    again = landmark_register.register_to_group([p.image for p in photos], jittered(photos), flags)
    for k, (a, j) in enumerate(zip(again, jittered(photos))):
        assert np.array_equal(a, j) != flags[k]


def test_no_point_moves_further_than_the_limit_and_the_result_repeats(photos):
    scattered = jittered(photos, seed=9, spread=0.08)
    images = [p.image for p in photos]
    inputs = [s.copy() for s in scattered]
    moved = landmark_register.register_to_group(images, scattered)
    assert all(np.array_equal(s, i) for s, i in zip(scattered, inputs))  # inputs are not modified
    shift = max(np.linalg.norm(m - s, axis=1).max() / landmark_register.pupil_distance(s) for m, s in zip(moved, scattered))
    assert 0 < shift <= landmark_register.MAX_SHIFT + 1e-9
    again = landmark_register.register_to_group(images, scattered)
    assert all(a.tobytes() == m.tobytes() for a, m in zip(again, moved))


def test_groups_too_small_come_back_unchanged_and_bad_input_is_named(photos):
    two = [p.points for p in photos[:2]]
    assert all(np.array_equal(a, b) for a, b in zip(landmark_register.register_to_group([p.image for p in photos[:2]], two), two))
    with pytest.raises(ValueError, match="one landmark set and one movable flag per image"):
        landmark_register.register_to_group([p.image for p in photos[:3]], two)
