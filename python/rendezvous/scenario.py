"""Scenarios (docs/scenario-format.md) from YAML files, YAML text or Python dicts."""
import json
import os

import _rendezvous as _core

InvalidArgument = _core.InvalidArgument
InvalidArgument.__doc__ = (
    "A caller mistake (ValueError). The message is the one line `rendezvous` prints "
    "after 'rendezvous: error: '.")
ScenarioError = _core.ScenarioError
ScenarioError.__doc__ = (
    "An invalid scenario: malformed YAML, an unknown key, a bad value or a bad override "
    "(a ValueError). The message is the path-named line the CLI prints, e.g. "
    "'controller.k_c: must be > 0, got -1'.")
SweepError = _core.SweepError
SweepError.__doc__ = "An invalid sweep block or sweep option (a ValueError); the message names the key."
OutputError = _core.OutputError
OutputError.__doc__ = "An output folder cannot be created or written (an OSError)."


def _json_default(value):
    # numpy scalars and arrays (and anything else with tolist) as plain numbers/lists
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError("scenario values must be numbers, strings, lists or dicts, got %s"
                    % type(value).__name__)


class Scenario:
    """A parsed and validated scenario, immutable.

    Build one with :meth:`from_yaml`, :meth:`from_text` or :meth:`from_dict`; each
    applies ``overrides`` ("key.path=value", as ``rendezvous run --set``) and raises
    :class:`ScenarioError` with the CLI's message when the scenario is invalid.
    :meth:`to_yaml` gives the resolved scenario (every default and random draw
    written out): running it with the CLI gives the same bits as :func:`rendezvous.run`.
    """

    __slots__ = ("_impl", "_source", "_overrides")

    def __init__(self, impl, source, overrides):
        """Internal: use from_yaml, from_text or from_dict."""
        self._impl = impl
        self._source = source          # ("path", path) or ("text", text, origin)
        self._overrides = tuple(overrides)

    @classmethod
    def from_yaml(cls, path, overrides=()):
        """Reads a scenario file (as ``rendezvous run PATH --set ...``)."""
        path = os.fspath(path)
        overrides = [str(o) for o in overrides]
        return cls(_core.Scenario.load(path, overrides), ("path", path), overrides)

    @classmethod
    def from_text(cls, text, overrides=(), origin="<string>"):
        """Parses YAML text; ``origin`` names it in error messages."""
        overrides = [str(o) for o in overrides]
        return cls(_core.Scenario.parse(text, overrides, origin), ("text", text, origin),
                   overrides)

    @classmethod
    def from_dict(cls, d, overrides=(), origin="<dict>"):
        """A scenario from nested dicts and lists with the keys of a scenario file.

        numpy scalars and arrays are accepted as values.
        """
        if not isinstance(d, dict):
            raise ScenarioError("%s: expected a dict of scenario keys, got %s"
                                % (origin, type(d).__name__))
        # JSON is YAML: the dict goes through the same parser as a file, and Python's
        # float repr is the shortest text that reads back to the same double.
        text = json.dumps(d, default=_json_default)
        return cls.from_text(text, overrides, origin)

    def with_overrides(self, *overrides):
        """The same source with more overrides, e.g. ``sc.with_overrides("controller.k_c=2")``.

        Random draws (initial poses, random graphs) are redone from the scenario's
        seed, as ``rendezvous run --set`` does.
        """
        more = list(self._overrides) + [str(o) for o in overrides]
        if self._source[0] == "path":
            return Scenario.from_yaml(self._source[1], more)
        return Scenario.from_text(self._source[1], more, self._source[2])

    def with_seed(self, seed):
        """The same source with another seed (new random initial poses and graphs)."""
        return self.with_overrides("seed=%d" % int(seed))

    def to_yaml(self, path=None):
        """The resolved scenario as YAML text; written to ``path`` too when given."""
        text = self._impl.to_yaml()
        if path is not None:
            with open(os.fspath(path), "w") as f:
                f.write(text)
        return text

    @property
    def name(self):
        """The scenario's name (the CLI's default output folder is out/<name>)."""
        return self._impl.name

    @property
    def description(self):
        return self._impl.description

    @property
    def seed(self):
        """The seed of every random draw."""
        return self._impl.seed

    @property
    def robot_names(self):
        return list(self._impl.robot_names)

    @property
    def model_names(self):
        """Each robot's model type: unicycle, point_mass, two_link_arm."""
        return list(self._impl.model_names)

    @property
    def num_robots(self):
        return len(self._impl.robot_names)

    @property
    def num_dofs(self):
        """d: the dimension of q (every robot of a team shares it)."""
        return self._impl.num_dofs

    @property
    def duration(self):
        """Simulated time [s]."""
        return self._impl.duration

    @property
    def delta(self):
        """The proximity threshold of the practical bearing (22) [m]."""
        return self._impl.delta

    def __repr__(self):
        return "<rendezvous.Scenario %s: %s>" % (self.name, self._impl.describe())


def as_scenario(scenario):
    """A Scenario from a Scenario, a path (str or os.PathLike) or a dict."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, dict):
        return Scenario.from_dict(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.from_yaml(scenario)
    raise TypeError("expected a rendezvous.Scenario, a scenario file path or a dict, got %s"
                    % type(scenario).__name__)
