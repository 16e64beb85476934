"""Controllers used by the tests: one well-behaved, the others broken on purpose."""

from __future__ import annotations

from cvtsc_bench.controllers import Controller


class Alternating(Controller):
    """Cycles through the actions every 10 s (deterministic)."""

    def reset(self, env) -> None:
        self.env = env

    def act(self, observations, infos):
        return {a: int(self.env.time // 10) % self.env.action_space(a).n for a in observations}


class OutOfRange(Controller):
    def act(self, observations, infos):
        return {a: 99 for a in observations}


class NotADict(Controller):
    def act(self, observations, infos):
        return [0]


class Raises(Controller):
    def act(self, observations, infos):
        raise RuntimeError("boom")


class RaisesOnReset(Controller):
    def reset(self, env) -> None:
        raise KeyError("missing")

    def act(self, observations, infos):
        return {a: 0 for a in observations}
