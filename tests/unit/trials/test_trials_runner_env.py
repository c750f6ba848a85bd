"""The trials runner turns off Ray's observability extras, unless the user set them."""

from __future__ import annotations

from ikeabot.trials.run import QUIET_RAY_ENV, quiet_ray


def test_quiet_ray_sets_what_the_user_left_unset() -> None:
    env = {"RAY_enable_metrics_collection": "1", "PATH": "/bin"}
    quiet_ray(env)
    assert env["RAY_enable_metrics_collection"] == "1"  # the user's choice stays
    assert env["PATH"] == "/bin"
    for key, value in QUIET_RAY_ENV:
        if key != "RAY_enable_metrics_collection":
            assert env[key] == value
    assert env["RAY_USAGE_STATS_ENABLED"] == "0"
