"""How the thesis is read where it is open or says two things (docs/reproduction.md, "Readings").

Every switch defaults to this package's reading ("ours"); the preset ``thesis`` takes the listing's
literal one for every switch not given, and ``thesis_figures`` the same but the cone's yaw in
radians, as the thesis's Figures 5.6 and 5.7 show it ran.  Each choice cites the § it reads:

- ``bounds``: ``enforced`` clips every pose into the map's bounds; ``ignored`` evaluates the pose
  the method proposes as it is (§4.3's listing passes ``bounds``, but the thesis's scipy, at least
  1.1 as it tried trust-constr (§3.7), ignored them: Powell before 1.5, Nelder-Mead before 1.7,
  COBYLA before 1.11).  What a pose outside the room sees is the sonar model's answer.
- ``pose_applied``: ``best``, the best pose the method evaluated; ``result``, minimize's x, "the
  variation of x0 that reached the lowest value" (§3.7), which on a step function need not be the
  best pose evaluated.
- ``recommend_trigger`` and ``recommend_after`` (N): ``stalled_cycles``, recommend_pose after N
  cycles each gaining less than ``margin`` ("when there is no significant change", §4.4.4);
  ``failed_attempts``, after N evaluations, counted since the last recommended start, whose pose
  would have seen no unseen point ("after five hundred failed attempts to find a pose that lowers
  the unseen points", §3.7).
- ``cone_limit``, ``range_limit``, ``incidence_limit``: each limit ``inclusive`` or ``strict``.
  The listing (§4.4.3) has the cone's inequality inclusive (f <= 0), the range strict (0 < d < h)
  and the incidence strict (|p - 180| < 45); the text (§3.8.1) writes the cone's strictly (F < 0).
- ``yaw_units``: the cone reads the pose's yaw in ``radians`` or, as the listing's cone converts it
  (§4.4.3), in ``degrees``, while the listing's bounds are radians (§4.3).
- ``start_poses``: ``ours``, §4.3's 20 poses centred on the map's bounds; ``listing``, the listing's
  own numbers (x and y in {2, 3}, z in {1, 2}, and the four centre poses), whatever the map.

The listing's neighbour graph (§4.4: a Delaunay triangulation of the first 2,550 points in x and z,
and the pairs i <-> i + 2,500) is not a switch: it joins only the points of the square's first
wall and the first column of its third, and is no graph of the other maps (docs/reproduction.md).
"""

from dataclasses import dataclass, fields

from dron_path import settings

CHOICES = {"bounds": ("enforced", "ignored"), "pose_applied": ("best", "result"),
           "recommend_trigger": ("stalled_cycles", "failed_attempts"), "cone_limit": ("inclusive", "strict"),
           "range_limit": ("inclusive", "strict"), "incidence_limit": ("inclusive", "strict"),
           "yaw_units": ("radians", "degrees"), "start_poses": ("ours", "listing")}
PRESETS = {
    "ours": {"bounds": "enforced", "pose_applied": "best", "recommend_trigger": "stalled_cycles",
             "recommend_after": 1, "cone_limit": "inclusive", "range_limit": "inclusive",
             "incidence_limit": "inclusive", "yaw_units": "radians", "start_poses": "ours"},
    # the listing, literally (§3.7, §4.3, §4.4.3)
    "thesis": {"bounds": "ignored", "pose_applied": "result", "recommend_trigger": "failed_attempts",
               "recommend_after": 500, "cone_limit": "inclusive", "range_limit": "strict",
               "incidence_limit": "strict", "yaw_units": "degrees", "start_poses": "listing"},
}
# the listing as its figures show it ran: its cone's yaw in radians (Figure 5.6's first pose sees its
# 3.38 % only so, 0.33 % in degrees; Nelder-Mead's first pose is Figure 5.7's, docs/reproduction.md)
PRESETS["thesis_figures"] = dict(PRESETS["thesis"], yaw_units="radians")


@dataclass(frozen=True)
class Reading:
    """config/coverage.yaml's ``reading``, every switch resolved (see the module's docstring)."""

    preset: str
    bounds: str
    pose_applied: str
    recommend_trigger: str
    recommend_after: int
    cone_limit: str
    range_limit: str
    incidence_limit: str
    yaw_units: str
    start_poses: str

    def __post_init__(self):
        if self.preset not in PRESETS:
            raise ValueError(f"reading/preset must be one of {', '.join(PRESETS)}, got {self.preset!r}")
        for name, allowed in CHOICES.items():
            if getattr(self, name) not in allowed:
                raise ValueError(f"reading/{name} must be one of {', '.join(allowed)}, got {getattr(self, name)!r}")
        if isinstance(self.recommend_after, bool) or not isinstance(self.recommend_after, int) \
                or self.recommend_after < 1:
            raise ValueError(f"reading/recommend_after must be a whole number >= 1, got {self.recommend_after!r}")

    @classmethod
    def from_dict(cls, values=None):
        """``values`` (any subset of config/coverage.yaml's ``reading``; a switch left null takes its
        preset's value) over the defaults; ValueError names a bad key or value."""
        values = settings.merged(settings.defaults("coverage.yaml")["reading"], values, "reading")
        preset = values["preset"]
        if preset not in PRESETS:
            raise ValueError(f"reading/preset must be one of {', '.join(PRESETS)}, got {preset!r}")
        return cls(preset=preset, **{name: PRESETS[preset][name] if values[name] is None else values[name]
                                     for name in PRESETS[preset]})

    def differences(self):
        """{switch: value} where this reading is not ours."""
        return {f.name: getattr(self, f.name) for f in fields(self)
                if f.name != "preset" and getattr(self, f.name) != PRESETS["ours"][f.name]}

    def label(self):
        """'ours', 'thesis', or the preset with what differs from it, e.g. 'ours+bounds=ignored'."""
        base = PRESETS[self.preset]
        changed = [f"{name}={getattr(self, name)}" for name in base if getattr(self, name) != base[name]]
        return "+".join([self.preset, *changed])
