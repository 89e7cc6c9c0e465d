"""Likelihood-field Monte Carlo localization: amcl's algorithm in numpy.

Poses are (x, y, yaw); particles are an (N, 3) array in the map frame with weights summing to 1.
One filter update (`Localizer.update`) is amcl's: once odometry has moved more than update_min_d
or update_min_a, apply the odometry motion model, weigh the particles with the likelihood field,
and every resample_interval updates resample (low variance, KLD-sized, with optional random
particles from recovery_alpha_slow/fast).
"""
import math
from dataclasses import dataclass, fields

import numpy as np

from .errors import InputError
from .pose2d import wrap

# amcl's KLD histogram and cluster bins: 0.5 m, 0.5 m, 10 degrees.
BIN_XY = 0.5
BIN_YAW = math.radians(10.0)
N_YAW_BINS = 36

# RViz's 2D Pose Estimate covariance, which is also amcl's initial_cov_* default.
DEFAULT_COV = np.diag([0.25, 0.25, (math.pi / 12) ** 2])


# amcl's parameter name -> LocalizerConfig field
AMCL_PARAMS = {
    "min_particles": "min_particles", "max_particles": "max_particles", "kld_err": "kld_err",
    "kld_z": "kld_z", "update_min_d": "update_min_d", "update_min_a": "update_min_a",
    "resample_interval": "resample_interval", "laser_z_hit": "z_hit", "laser_z_rand": "z_rand",
    "laser_sigma_hit": "sigma_hit", "laser_likelihood_max_dist": "likelihood_max_dist",
    "laser_max_beams": "max_beams", "laser_min_range": "laser_min_range",
    "laser_max_range": "laser_max_range", "odom_alpha1": "alpha1", "odom_alpha2": "alpha2",
    "odom_alpha3": "alpha3", "odom_alpha4": "alpha4",
    "recovery_alpha_slow": "recovery_alpha_slow", "recovery_alpha_fast": "recovery_alpha_fast",
    "odom_model_type": "odom_model_type", "laser_model_type": "laser_model_type",
}
ODOM_MODELS = ("diff", "diff-corrected")
LASER_MODELS = ("likelihood_field",)


@dataclass
class LocalizerConfig:
    """amcl's filter, laser and odometry parameters (names without the laser_/odom_ prefix)."""
    min_particles: int = 100
    max_particles: int = 5000
    kld_err: float = 0.01
    kld_z: float = 0.99  # used as the normal quantile itself, as amcl does
    update_min_d: float = 0.2
    update_min_a: float = math.pi / 6
    resample_interval: int = 2
    z_hit: float = 0.95
    z_rand: float = 0.05
    sigma_hit: float = 0.2
    likelihood_max_dist: float = 2.0
    max_beams: int = 30
    laser_min_range: float = -1.0  # <0: the scan's own range_min / range_max
    laser_max_range: float = -1.0
    alpha1: float = 0.2  # rotation noise from rotation
    alpha2: float = 0.2  # rotation noise from translation
    alpha3: float = 0.2  # translation noise from translation
    alpha4: float = 0.2  # translation noise from rotation
    recovery_alpha_slow: float = 0.001  # amcl's; 0 disables random-particle recovery
    recovery_alpha_fast: float = 0.1
    odom_model_type: str = "diff"  # amcl's default; "diff-corrected" reads alphas as variances
    laser_model_type: str = "likelihood_field"

    @classmethod
    def from_amcl_params(cls, params):
        """From amcl's parameter names (a node's private params or config/localizer.yaml); names
        that are not filter parameters (frames, topics) are ignored."""
        return cls(**{AMCL_PARAMS[k]: v for k, v in params.items() if k in AMCL_PARAMS})

    def __post_init__(self):
        if self.odom_model_type not in ODOM_MODELS:
            raise InputError(f"localizer: odom_model_type: '{self.odom_model_type}' is not "
                             f"supported by the built-in localizer (only {', '.join(ODOM_MODELS)});"
                             " use localizer:=amcl for it")
        if self.laser_model_type not in LASER_MODELS:
            raise InputError(f"localizer: laser_model_type: '{self.laser_model_type}' is not "
                             "supported by the built-in localizer (only likelihood_field); use "
                             "localizer:=amcl for it")
        for f in fields(self):
            if f.name in ("odom_model_type", "laser_model_type"):
                continue
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(f"localizer: {f.name}: expected a finite number, got {v!r}")
        checks = [
            ("min_particles", self.min_particles >= 1, "at least 1"),
            ("max_particles", self.max_particles >= self.min_particles, ">= min_particles"),
            ("kld_err", self.kld_err > 0, "> 0"),
            ("update_min_d", self.update_min_d >= 0, ">= 0"),
            ("update_min_a", self.update_min_a >= 0, ">= 0"),
            ("resample_interval", self.resample_interval >= 1, "at least 1"),
            ("z_hit", self.z_hit >= 0, ">= 0"),
            ("z_rand", self.z_rand >= 0, ">= 0"),
            ("sigma_hit", self.sigma_hit > 0, "> 0"),
            ("likelihood_max_dist", self.likelihood_max_dist > 0, "> 0"),
            ("max_beams", self.max_beams >= 1, "at least 1"),
            ("recovery_alpha_slow", 0 <= self.recovery_alpha_slow <= 1, "in [0, 1]"),
            ("recovery_alpha_fast", 0 <= self.recovery_alpha_fast <= 1, "in [0, 1]"),
        ] + [(f"alpha{i}", getattr(self, f"alpha{i}") >= 0, ">= 0") for i in range(1, 5)]
        for name, ok, expected in checks:
            if not ok:
                raise InputError(f"localizer: {name}: expected {expected}, got "
                                 f"{getattr(self, name)!r}")
        self.min_particles, self.max_particles = int(self.min_particles), int(self.max_particles)
        self.resample_interval, self.max_beams = int(self.resample_interval), int(self.max_beams)


# -- odometry motion model ----------------------------------------------------------------------
def sample_motion_diff(particles, odom_old, odom_new, alphas, rng, corrected=True):
    """Move particles by the odometry change odom_old -> odom_new, sampling the noise of the
    rotate-translate-rotate model (Probabilistic Robotics table 5.6). corrected: the alphas
    scale variances (amcl's "diff-corrected"); otherwise they scale standard deviations,
    amcl's original "diff" (whose defaults of 0.2 assume that)."""
    a1, a2, a3, a4 = alphas
    dx, dy = odom_new[0] - odom_old[0], odom_new[1] - odom_old[1]
    trans = math.hypot(dx, dy)
    # Below 1 cm the heading of the translation is noise; treat it as a pure rotation.
    rot1 = 0.0 if trans < 0.01 else float(wrap(math.atan2(dy, dx) - odom_old[2]))
    rot2 = float(wrap(odom_new[2] - odom_old[2] - rot1))
    # Driving backwards reads as rot1 ~ pi; noise scales with the smaller of the two readings
    # so reversing is not penalised as a half turn.
    rot1_n = min(abs(rot1), abs(float(wrap(rot1 - math.pi))))
    rot2_n = min(abs(rot2), abs(float(wrap(rot2 - math.pi))))
    spread = math.sqrt if corrected else float
    n = len(particles)
    rot1_hat = rot1 - rng.normal(0.0, spread(a1 * rot1_n ** 2 + a2 * trans ** 2), n)
    trans_hat = trans - rng.normal(0.0, spread(a3 * trans ** 2 + a4 * (rot1_n ** 2 + rot2_n ** 2)),
                                   n)
    rot2_hat = rot2 - rng.normal(0.0, spread(a1 * rot2_n ** 2 + a2 * trans ** 2), n)
    out = np.empty_like(particles)
    heading = particles[:, 2] + rot1_hat
    out[:, 0] = particles[:, 0] + trans_hat * np.cos(heading)
    out[:, 1] = particles[:, 1] + trans_hat * np.sin(heading)
    out[:, 2] = wrap(heading + rot2_hat)
    return out


# -- likelihood-field sensor model --------------------------------------------------------------
def select_beams(ranges, angles, range_min, range_max, max_beams):
    """The usable beams, at most max_beams of them evenly spread: NaN, inf, negative, below
    range_min and at or beyond range_max (no return) are dropped, as amcl skips them; choosing
    among the valid ones keeps max_beams informative beams when many read max range."""
    ranges = np.asarray(ranges, dtype=float).ravel()
    angles = np.asarray(angles, dtype=float).ravel()
    if ranges.shape != angles.shape:
        raise InputError(f"scan: {len(ranges)} ranges but {len(angles)} angles")
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(ranges) & (ranges >= max(range_min, 0.0)) & (ranges < range_max)
    ok &= np.isfinite(angles)
    return evenly_spread(ranges[ok], angles[ok], max_beams)


def evenly_spread(ranges, angles, max_beams):
    """At most max_beams of the beams (ranges, angles), evenly spread over them."""
    if len(ranges) <= max_beams:
        return ranges, angles
    idx = np.round(np.linspace(0, len(ranges) - 1, max_beams)).astype(int)
    return ranges[idx], angles[idx]


def beam_endpoints(poses, ranges, angles, laser_pose):
    """Map coordinates (each (n_poses, n_beams)) of the beams' endpoints from robot poses."""
    cos_t, sin_t = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    lx = poses[:, 0] + cos_t * laser_pose[0] - sin_t * laser_pose[1]
    ly = poses[:, 1] + sin_t * laser_pose[0] + cos_t * laser_pose[1]
    # each beam's direction by the angle sum (one cos and sin per pose and per beam, not per
    # pair: half the time of the scan refinement's thousands of poses a frame)
    beam = np.asarray(angles) + laser_pose[2]
    cos_b, sin_b = np.cos(beam), np.sin(beam)
    return (lx[:, None] + ranges * (cos_t[:, None] * cos_b - sin_t[:, None] * sin_b),
            ly[:, None] + ranges * (sin_t[:, None] * cos_b + cos_t[:, None] * sin_b))


class LikelihoodField:
    """Distance-to-nearest-obstacle lookup scoring beam endpoints, as amcl's likelihood_field."""

    def __init__(self, gridmap, max_dist, sigma_hit, z_hit, z_rand):
        self.map = gridmap
        self.max_dist = float(max_dist)
        self.dist = gridmap.distance_to_obstacle(max_dist).astype(np.float32)
        self.sigma_hit, self.z_hit, self.z_rand = float(sigma_hit), float(z_hit), float(z_rand)

    def distances(self, x, y):
        """Distance to the nearest obstacle at map points; off the map reads max_dist."""
        row, col = self.map.world_to_cell(x, y)
        inside = self.map.inside(row, col)
        out = np.full(np.shape(row), self.max_dist, dtype=np.float32)
        out[inside] = self.dist[row[inside], col[inside]]
        return out

    def likelihood(self, particles, ranges, angles, laser_pose, range_max):
        """Per-particle score 1 + sum over beams of pz^3, amcl's ad-hoc mix that stays less
        peaked than a product of per-beam likelihoods. ranges, angles: already selected beams;
        angles in the frame of laser_pose (x, y, yaw in the base frame)."""
        z = self.distances(*beam_endpoints(particles, ranges, angles, laser_pose))
        pz = (self.z_hit * np.exp(-(z * z) / (2.0 * self.sigma_hit ** 2))
              + self.z_rand / range_max)
        return 1.0 + (pz ** 3).sum(axis=1)


# -- resampling and KLD -------------------------------------------------------------------------
def low_variance_resample(weights, n, rng):
    """Indices of n particles drawn with one random offset and n equal steps over the CDF."""
    cdf = np.cumsum(weights)
    cdf /= cdf[-1]
    steps = (rng.random() + np.arange(n)) / n
    return np.minimum(np.searchsorted(cdf, steps, side="right"), len(weights) - 1)


def kld_sample_count(k, err, z, min_n, max_n):
    """Particles needed so that, with bound z, the KL distance to the true posterior stays below
    err when the samples occupy k histogram bins (Fox 2003); amcl's limits for k <= 1."""
    k = np.asarray(k, dtype=float)
    b = 2.0 / (9.0 * np.maximum(k - 1.0, 1.0))
    n = np.ceil((k - 1.0) / (2.0 * err) * (1.0 - b + np.sqrt(b) * z) ** 3)
    return np.where(k <= 1, max_n, np.clip(n, min_n, max_n)).astype(int)


def pose_bins(particles):
    """Integer histogram bins (ix, iy, iyaw) of poses; iyaw in [0, N_YAW_BINS)."""
    ix = np.floor(particles[:, 0] / BIN_XY).astype(np.int64)
    iy = np.floor(particles[:, 1] / BIN_XY).astype(np.int64)
    iyaw = np.floor((wrap(particles[:, 2]) + np.pi) / BIN_YAW).astype(np.int64) % N_YAW_BINS
    return np.stack([ix, iy, iyaw], axis=1)


def _bin_codes(bins, frame=None):
    """One int64 per bin; frame (the corner and the y span, from the set's bins by default)
    keeps codes unique within the set's extent and one bin around it."""
    if frame is None:
        frame = bins[:, :2].min(axis=0) - 1, bins[:, 1].max() - bins[:, 1].min() + 3
    (x0, y0), span_y = frame
    return ((bins[:, 0] - x0) * span_y + (bins[:, 1] - y0)) * N_YAW_BINS + bins[:, 2], frame


def kld_resample_size(particles, weights, cfg, rng):
    """amcl's KLD size: draw particles one by one (here all at once, then read prefixes) and stop
    as soon as the count reaches the bound for the bins occupied so far."""
    if cfg.min_particles == cfg.max_particles:
        return cfg.max_particles
    cdf = np.cumsum(weights)
    draws = np.minimum(np.searchsorted(cdf, rng.random(cfg.max_particles) * cdf[-1], "right"),
                       len(weights) - 1)
    codes, _ = _bin_codes(pose_bins(particles[draws]))
    first = np.zeros(len(codes), dtype=bool)
    first[np.unique(codes, return_index=True)[1]] = True
    need = kld_sample_count(np.cumsum(first), cfg.kld_err, cfg.kld_z, cfg.min_particles,
                            cfg.max_particles)
    enough = np.flatnonzero(np.arange(1, len(codes) + 1) >= need)
    return int(max(cfg.min_particles, enough[0] + 1)) if len(enough) else cfg.max_particles


# -- clusters and estimate ----------------------------------------------------------------------
def cluster_labels(particles):
    """Cluster index per particle: connected components of occupied histogram bins (26-
    neighbourhood, yaw wrapping), as amcl's kd-tree clustering."""
    bins = pose_bins(particles)
    codes, frame = _bin_codes(bins)
    uniq, first, bin_of = np.unique(codes, return_index=True, return_inverse=True)
    ub = bins[first]
    a_list, b_list = [], []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dt in (-1, 0, 1):
                if dx == dy == dt == 0:
                    continue
                nb = ub + np.array([dx, dy, 0])
                nb[:, 2] = (ub[:, 2] + dt) % N_YAW_BINS
                c, _ = _bin_codes(nb, frame)
                pos = np.minimum(np.searchsorted(uniq, c), len(uniq) - 1)
                hit = uniq[pos] == c
                a_list.append(np.flatnonzero(hit))
                b_list.append(pos[hit])
    a, b = np.concatenate(a_list), np.concatenate(b_list)
    order = np.argsort(a, kind="stable")
    a, b = a[order], b[order]
    heads = np.flatnonzero(np.r_[True, a[1:] != a[:-1]]) if len(a) else np.zeros(0, int)
    labels = np.arange(len(uniq))
    while True:  # min-label propagation with pointer jumping; labels only decrease, so it ends
        new = labels.copy()
        if len(a):
            new[a[heads]] = np.minimum(new[a[heads]], np.minimum.reduceat(labels[b], heads))
        new = new[new]
        if np.array_equal(new, labels):
            break
        labels = new
    return np.unique(labels, return_inverse=True)[1][bin_of]


def _mean_pose(p, w):
    w = w / w.sum()
    c, s = (w * np.cos(p[:, 2])).sum(), (w * np.sin(p[:, 2])).sum()
    return np.array([(w * p[:, 0]).sum(), (w * p[:, 1]).sum(), math.atan2(s, c)]), math.hypot(c, s)


@dataclass
class Estimate:
    pose: np.ndarray  # x, y, yaw: weighted mean of the heaviest cluster (amcl's estimate)
    covariance: np.ndarray  # 6x6 (x, y, z, roll, pitch, yaw) over the whole set, as amcl's
    n_particles: int
    n_clusters: int
    cluster_weight: float  # weight of the heaviest cluster in [0, 1]

    @property
    def settled(self):
        """The filter has decided: one cluster holds over 90 % of the weight and the set is
        tight (sd(x, y) under 0.22 m, sd(yaw) under 13°)."""
        cov = self.covariance
        return self.cluster_weight > 0.9 and cov[0, 0] + cov[1, 1] < 0.1 and cov[5, 5] < 0.05


def estimate(particles, weights):
    """amcl's published estimate: the heaviest cluster's mean and the whole set's covariance."""
    labels = cluster_labels(particles)
    cw = np.bincount(labels, weights=weights)
    best = int(np.argmax(cw))
    sel = labels == best
    pose, _ = _mean_pose(particles[sel], weights[sel])
    mean, r = _mean_pose(particles, weights)
    w = weights / weights.sum()
    d = particles[:, :2] - mean[:2]
    cov = np.zeros((6, 6))
    cov[:2, :2] = (w[:, None, None] * d[:, :, None] * d[:, None, :]).sum(axis=0)
    # Circular variance of yaw from the mean resultant length r.
    cov[5, 5] = -2.0 * math.log(max(r, 1e-300))
    return Estimate(pose, cov, len(particles), int(cw.size), float(cw[best] / cw.sum()))


# -- the filter ---------------------------------------------------------------------------------
class Localizer:
    """Monte Carlo localizer on one GridMap. Call update() with every scan and the odometry pose
    at its time; read estimate() when it returns True."""

    def __init__(self, gridmap, config=None, rng=None, pose=(0.0, 0.0, 0.0), cov=DEFAULT_COV):
        self.config = config or LocalizerConfig()
        self.rng = rng if rng is not None else np.random.default_rng()
        self.set_map(gridmap)
        self.odom = None  # odometry pose of the last filter update
        self.updates = 0  # filter updates since the start
        self.resampled = False  # whether the last update resampled
        self.set_pose(pose, cov)

    def set_map(self, gridmap):
        """Use a new map; particles are kept."""
        if gridmap.data.size == 0:
            raise InputError(f"{gridmap.source}: map has no cells")
        c = self.config
        self.map = gridmap
        self.field = LikelihoodField(gridmap, c.likelihood_max_dist, c.sigma_hit, c.z_hit, c.z_rand)
        self.free_cells = np.flatnonzero(gridmap.free.ravel())

    def set_pose(self, pose, cov):
        """Reset to max_particles drawn from a Gaussian: pose (x, y, yaw), cov 3x3 or the 6x6
        REP 103 covariance of a PoseWithCovariance."""
        cov = np.asarray(cov, dtype=float)
        if cov.shape == (6, 6):
            cov = cov[np.ix_([0, 1, 5], [0, 1, 5])]
        pose = np.asarray(pose, dtype=float)
        if cov.shape != (3, 3) or pose.shape != (3,) or not (np.isfinite(cov).all()
                                                               and np.isfinite(pose).all()):
            raise InputError("initial pose: expected finite (x, y, yaw) and a 3x3 or 6x6 "
                             "covariance")
        vals, vecs = np.linalg.eigh((cov + cov.T) / 2)
        std = np.sqrt(np.clip(vals, 0.0, None))  # a slightly negative eigenvalue means none
        n = self.config.max_particles
        p = pose + (self.rng.standard_normal((n, 3)) * std) @ vecs.T
        p[:, 2] = wrap(p[:, 2])
        self._reset(p)

    def global_localization(self):
        """Reset to max_particles uniform over the map's free cells, any heading."""
        self._reset(self.uniform_poses(self.config.max_particles))

    def uniform_poses(self, n):
        if len(self.free_cells) == 0:
            raise InputError(f"{self.map.source}: map has no free cells to spread particles over")
        cells = self.rng.choice(self.free_cells, n)
        x, y = self.map.cell_to_world(*np.divmod(cells, self.map.width))
        jitter = (self.rng.random((n, 2)) - 0.5) * self.map.resolution
        return np.stack([x + jitter[:, 0], y + jitter[:, 1],
                         self.rng.uniform(-np.pi, np.pi, n)], axis=1)

    def request_nomotion_update(self):
        self.force = True

    def _reset(self, particles):
        self.particles = particles
        self.weights = np.full(len(particles), 1.0 / len(particles))
        self.w_slow = self.w_fast = 0.0
        self.force = True
        self.resample_count = 0  # updates since the reset: amcl resamples every resample_interval

    def update(self, odom_pose, ranges, angles, laser_pose=(0.0, 0.0, 0.0), range_min=0.0,
               range_max=float("inf")):
        """One scan with the odometry pose at its time. Returns True when the filter updated
        (moved past update_min_d / update_min_a, first scan, or after a reset)."""
        c = self.config
        odom_pose = np.array(odom_pose, dtype=float)  # a copy: the caller may reuse its array
        if self.odom is not None:
            d = odom_pose - self.odom
            moved = (abs(d[0]) > c.update_min_d or abs(d[1]) > c.update_min_d
                     or abs(float(wrap(d[2]))) > c.update_min_a)
            if not (moved or self.force):
                return False
            self.particles = sample_motion_diff(
                self.particles, self.odom, odom_pose, (c.alpha1, c.alpha2, c.alpha3, c.alpha4),
                self.rng, corrected=c.odom_model_type == "diff-corrected")
        self.odom = odom_pose
        self.force = False
        self.updates += 1
        self.resample_count += 1
        self.resampled = False
        rmin = c.laser_min_range if c.laser_min_range >= 0 else range_min
        rmax = c.laser_max_range if c.laser_max_range > 0 else range_max
        r, a = select_beams(ranges, angles, rmin, rmax, c.max_beams)
        if len(r) == 0:
            # Nothing seen: the motion update alone; resampling would only lose diversity.
            return True
        # A scan without a finite range_max has no max-range reading to normalise z_rand by.
        norm = rmax if math.isfinite(rmax) and rmax > 0 else max(float(r.max()), 1.0)
        w = self.weights * self.field.likelihood(self.particles, r, a, laser_pose, norm)
        total = w.sum()
        self.weights = w / total if total > 0 and math.isfinite(total) else \
            np.full(len(w), 1.0 / len(w))
        if c.recovery_alpha_slow > 0 and total > 0:
            self.w_slow += c.recovery_alpha_slow * (total - self.w_slow)
            self.w_fast += c.recovery_alpha_fast * (total - self.w_fast)
        if self.resample_count % c.resample_interval == 0:
            self._resample()
            self.resampled = True
        return True

    def _resample(self):
        n = kld_resample_size(self.particles, self.weights, self.config, self.rng)
        p = self.particles[low_variance_resample(self.weights, n, self.rng)]
        if self.w_slow > 0:
            w_diff = max(0.0, 1.0 - self.w_fast / self.w_slow)
            inject = self.rng.random(n) < w_diff
            if inject.any() and len(self.free_cells):
                p[inject] = self.uniform_poses(int(inject.sum()))
                self.w_slow = self.w_fast = 0.0  # as amcl: restart the averages after injecting
        self.particles = p
        self.weights = np.full(n, 1.0 / n)

    def estimate(self):
        return estimate(self.particles, self.weights)
