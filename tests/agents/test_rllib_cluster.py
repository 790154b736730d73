"""RLlib on a Ray cluster: ``train(..., address=...)`` joins a running two-node cluster
(``ray.cluster_utils.Cluster``: a head and a worker node, one CPU each, on this machine)
and the two env runners sample on both nodes.

Skipped without Ray; CI runs it in the RLlib venv (.ci/run) like test_rllib_training.py.
"""

from __future__ import annotations

import pytest

ray = pytest.importorskip("ray")
pytest.importorskip("ray.rllib")
pytest.importorskip("torch")

from agents.rllib.config import parse_rllib_config  # noqa: E402
from agents.rllib.train import train  # noqa: E402

BATCH = 200


@pytest.fixture()
def two_node_cluster():
    from ray.cluster_utils import Cluster
    if ray.is_initialized():
        ray.shutdown()
    cluster = Cluster(initialize_head=True,
                      head_node_args={"num_cpus": 1, "include_dashboard": False})
    cluster.add_node(num_cpus=1)
    cluster.wait_for_nodes()
    yield cluster
    ray.shutdown()
    cluster.shutdown()


def test_train_joins_a_cluster_and_samples_on_both_nodes(tmp_path, two_node_cluster):
    cfg = parse_rllib_config({
        "algo": "rllib-marl",
        "env": {"thrust_scale_n": 2.0},
        "ppo": {"train_batch_size": BATCH, "minibatch_size": 100, "num_epochs": 1,
                "net_arch": [8, 8]},
        "train": {"total_env_steps": BATCH, "num_env_runners": 2,
                  "num_envs_per_env_runner": 1, "eval_freq": 0, "checkpoint_freq": 0},
    })
    lines: list[str] = []
    summary = train(cfg, tmp_path / "run", address=two_node_cluster.address, tb=False,
                    progress=lines.append, max_iterations=1)
    # the trainer joined the cluster (not a fresh local Ray): both nodes are visible,
    # and each node's single CPU holds one env runner
    assert len([n for n in ray.nodes() if n["Alive"]]) == 2
    assert summary["env_runner_nodes"] == 2
    assert "on 2 node(s)" in lines[0]
    assert summary["env_steps"] == BATCH
