"""Many runs in one process: each design compiled once, by the digest of what it is; the same
results on any thread as one after another."""

from __future__ import annotations

import numpy as np
from conftest import compiled

from modkit.design.dsl import parse_design
from modkit.digest import digest
from modkit.runs.request import RunRequest
from modkit.runs.worker import Worker
from modkit.shipped import shipped_designs
from modkit.sim.runtime import Simulation

QUADRUPED = shipped_designs()["quadruped"]


def test_a_design_has_one_digest_however_its_file_is_laid_out():
    text = QUADRUPED.read_text()
    laid_out = parse_design("# a comment\n" + text.replace("\n", "\n\n"), "other.yaml")
    assert digest(parse_design(text, "a.yaml")) == digest(laid_out)
    renamed = parse_design(text.replace("name: quadruped", "name: quadruped2", 1), "a.yaml")
    assert digest(renamed) != digest(laid_out)


def test_a_worker_compiles_each_design_once_and_runs_alike_on_threads():
    worker = Worker()
    requests = [RunRequest(QUADRUPED, seed=seed, duration=4.0) for seed in (0, 1)]
    one = worker.run_many(requests, threads=1)
    two = worker.run_many(requests, threads=2)
    assert worker.compiles == 1
    for a, b in zip(one, two):
        assert np.array_equal(a.k, b.k) and a.sigma == b.sigma and a.summary == b.summary
    assert not np.array_equal(one[0].k, one[1].k)  # the seed reaches the sensor noise
    assert one[0].digest == one[1].digest and abs(one[0].simulated["walking"] - 4.0) < 1e-9


def test_simulations_of_one_robot_each_have_a_model_of_their_own():
    robot = compiled("quadruped")
    a, b = Simulation(robot), Simulation(robot)
    before = float(b.model.body_mass[b.root_body])
    a.add_body_mass(1.0)
    assert float(b.model.body_mass[b.root_body]) == before
    assert float(Simulation(robot).model.body_mass[b.root_body]) == before
