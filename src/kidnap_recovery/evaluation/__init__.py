"""Evaluation campaigns (thesis §4.3): kidnap the simulated robot, recover, score, report.

    evaluate(world, library, trials, seed, out_dir, ...) -> summary dict (also DIR/summary.json)

views.py     what the camera sees, kidnap poses that see a trigger, altered worlds
campaigns.py the campaigns (random, offcentre, covered, adversarial, mcl) and their trials
scoring.py   one trial's scores, a campaign's figures, the goals
report.py    summary.json, trials.csv, report.md, PNG plots
"""
import os
import shlex

from ..gridmap import GridMap
from ..library import Library
from ..policy.params import RECOVERY_PARAMS
from ..sim.world import World
from .campaigns import CAMPAIGNS, MCL_TIME_S, Evaluation, mcl_params
from .report import write_all
from .scoring import goals, score, summarize
from .views import EvaluationError, is_thesis_library

__all__ = ["CAMPAIGNS", "Evaluation", "EvaluationError", "command_line", "evaluate", "goals",
           "mcl_params", "score", "summarize"]


def command_line(world, library, trials, seed, out_dir, resolution=None, pose_model="pnp",
                 anywhere=False, campaigns=("random",), map_path=None, profile=None):
    """The `kidnap_recovery evaluate` command that reproduces a run."""
    args = ["kidnap_recovery", "evaluate", "--world", world, "--library", library, "--trials",
            str(trials), "--seed", str(seed), "--out", out_dir]
    if map_path:
        args += ["--map", map_path]
    if resolution:
        args += ["--resolution", f"{resolution[0]}x{resolution[1]}"]
    if pose_model != "pnp":
        args += ["--pose-model", pose_model]
    if anywhere:
        args.append("--anywhere")
    if profile is not None and profile.name != "ideal":
        args += (["--profile", profile.name] if profile.name in ("realistic",) else
                 ["--perturb", ",".join(profile.parts)])
    args += ["--campaign", *campaigns]
    return " ".join(shlex.quote(str(a)) for a in args)


def evaluate(world_path, library_path, trials, seed, out_dir, resolution=None, pose_model="pnp",
             anywhere=False, campaigns=("random",), mcl_config=None, mcl_time=MCL_TIME_S,
             trials_per_campaign=None, map_path=None, profile=None):
    """Run the campaigns and write the outputs; returns the summary. trials_per_campaign
    (campaign -> count) overrides `trials` for some campaigns (bench/campaign.py); map_path:
    the map_server map the robot localizes against (default: the world's own map); profile a
    realistic.Profile (default: ideal)."""
    world = World.load(world_path)
    gridmap = GridMap.load(map_path) if map_path else None
    library = Library.load(library_path)
    camera = world.camera_model(*resolution) if resolution else world.camera
    mcl_config, mcl_source = (mcl_config, "given") if mcl_config else mcl_params()
    if os.path.isfile(mcl_source):
        mcl_source = os.path.relpath(mcl_source)
    ev = Evaluation(world, library, seed=seed, camera=camera, pose_model=pose_model,
                    asset_dir=out_dir, mcl_config=mcl_config, mcl_time=mcl_time, gridmap=gridmap,
                    profile=profile)
    counts = {c: (trials_per_campaign or {}).get(c, trials) for c in campaigns}
    by_campaign = {c: ev.run(c, counts[c], anywhere) for c in campaigns}
    settings = {"world": world_path, "library": library_path, "map": map_path,
                "world_name": world.name,
                "seed": seed, "resolution": f"{camera.width}x{camera.height}",
                "pose_model": pose_model, "anywhere": anywhere, "campaigns": list(campaigns),
                "trials": counts, "distance": list(ev.distance),
                "distances": ev.distances(), "mcl_time": ev.mcl_time,
                "mcl_params": mcl_source, "thesis_building": is_thesis_library(library),
                "recovery_params": os.path.relpath(RECOVERY_PARAMS),  # the node's search
                "profile": ev.profile.describe(),
                "unviewable_places": ev.unviewable,
                "command": command_line(world_path, library_path, trials, seed, out_dir,
                                        resolution, pose_model, anywhere, campaigns, map_path,
                                        ev.profile)}
    return write_all(out_dir, by_campaign, settings, ev.gridmap)
