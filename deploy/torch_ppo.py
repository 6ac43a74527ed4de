"""The PyTorch peer: PPO as people write it in Python (modelled on CleanRL's
ppo_continuous_action.py, one file), trained on truav.VectorEnv with a config's reward (its sim
section is the environment), networks, batch and PPO hyperparameters (its learn section). It is
the learner that truav's own (learner/, over DDS) is measured against (deploy/head_to_head.sh).

What it takes from the config (learn.*): policy_net and value_net (hidden_layers x hidden_width
ReLU, separate networks), initial_log_std (a state-independent log-std), learning_rate with
anneal_learning_rate over total_iterations (to final_learning_rate_fraction of it), adam_beta1,
adam_beta2, adam_epsilon, max_grad_norm, gamma, gae_lambda, clip_range, value_clip_range,
entropy_coef, value_coef, normalize_advantage, epochs, num_minibatches, target_kl,
normalize_observations with observation_clip, scale_rewards, num_envs, steps_per_rollout, seed.
What is CleanRL's own: orthogonal initialisation (gain sqrt(2), 0.01 for the action means, 1 for
the value), the running observation statistics updated at every step, the loop itself. What it
does not have (truav's actor-learner has them): the replay of failed starts
(learn.hard_start_*), training episodes longer than the task (dist.train_episode_steps): it
trains on the task itself, sim.episode.max_steps, Table 2's uniform starts.

It stops at --iterations, at --seconds of wall time, or as soon as its deterministic policy
(the action means) meets the config's dist.stop_at_criterion on that validation set (every
dist.stop_at_criterion.every_iterations iterations, the check counted in the wall time, as the
learner does). Then it evaluates that policy with truav.evaluate on --test-episodes of
--test-seed (truav-eval's evaluation, the same starts) and writes into --out: metrics.csv (one row
per iteration), validation.csv (every check), summary.json (the test evaluation), result.json
(iterations, env steps, wall and CPU time, time to the criterion or null).

Usage: PYTHONPATH=build/python:deploy python3 -B -m torch_ppo --config configs/default.pbtxt \\
           --out runs/torch-ppo [--seconds 240] [--iterations N] [--threads 2]
"""
import argparse
import csv
import json
import math
import os
import sys
import time

import numpy as np
import torch
from torch import nn
from torch.distributions.normal import Normal

import truav
from truavlib import stats


def layer_init(layer, std=math.sqrt(2), bias_const=0.0):
    torch.nn.init.orthogonal_(layer.weight, std)
    torch.nn.init.constant_(layer.bias, bias_const)
    return layer


def mlp(net, n_in, n_out, out_std):
    layers, width = [], n_in
    for _ in range(int(net["hidden_layers"])):
        layers += [layer_init(nn.Linear(width, int(net["hidden_width"]))), nn.ReLU()]
        width = int(net["hidden_width"])
    layers.append(layer_init(nn.Linear(width, n_out), std=out_std))
    return nn.Sequential(*layers)


class Agent(nn.Module):
    def __init__(self, learn):
        super().__init__()
        self.critic = mlp(learn["value_net"], truav.OBS_DIM, 1, 1.0)
        self.actor_mean = mlp(learn["policy_net"], truav.OBS_DIM, truav.ACT_DIM, 0.01)
        self.actor_logstd = nn.Parameter(torch.full((1, truav.ACT_DIM), float(learn["initial_log_std"])))

    def get_value(self, x):
        return self.critic(x)

    def get_action_and_value(self, x, action=None):
        mean = self.actor_mean(x)
        std = torch.exp(self.actor_logstd.expand_as(mean))
        dist = Normal(mean, std)
        if action is None:
            action = dist.sample()
        return action, dist.log_prob(action).sum(1), dist.entropy().sum(1), self.critic(x)


class RunningMeanStd:
    """Running mean and variance of the observations (as gymnasium's NormalizeObservation)."""

    def __init__(self, dim, clip, enabled):
        self.mean, self.var, self.count = np.zeros(dim), np.ones(dim), 1e-4
        self.clip, self.enabled = clip, enabled

    def update(self, x):
        if not self.enabled:
            return
        batch_mean, batch_var, n = x.mean(0), x.var(0), x.shape[0]
        delta, total = batch_mean - self.mean, self.count + n
        self.mean = self.mean + delta * n / total
        m2 = self.var * self.count + batch_var * n + delta ** 2 * self.count * n / total
        self.var, self.count = m2 / total, total

    def normalize(self, x):
        if not self.enabled:
            return x
        return np.clip((x - self.mean) / np.sqrt(self.var + 1e-8), -self.clip, self.clip)


class ReturnScaler:
    """Rewards divided by the running std of the discounted return (learn.scale_rewards)."""

    def __init__(self, n, gamma, enabled):
        self.ret, self.rms, self.gamma, self.enabled = np.zeros(n), RunningMeanStd(1, np.inf, True), gamma, enabled

    def __call__(self, reward, done):
        if not self.enabled:
            return reward
        self.ret = self.ret * self.gamma + reward
        self.rms.update(self.ret[:, None])
        self.ret[done] = 0.0
        return reward / np.sqrt(self.rms.var[0] + 1e-8)


def gae(rewards, values, next_value, final_values, terminated, truncated, gamma, lam):
    """Advantages and returns of a rollout (T x n arrays; next_value: V of the observation after
    the last step, n). At an episode's end the chain stops: a terminated step has no next value,
    a truncated one bootstraps from V(final observation) (final_values[t])."""
    T = rewards.shape[0]
    adv = np.zeros_like(rewards)
    last = np.zeros_like(next_value)
    for t in reversed(range(T)):
        nxt = next_value if t == T - 1 else values[t + 1]
        nxt = np.where(truncated[t], final_values[t], nxt)
        nxt = np.where(terminated[t], 0.0, nxt)
        cont = (~(terminated[t] | truncated[t])).astype(rewards.dtype)
        delta = rewards[t] + gamma * nxt - values[t]
        last = delta + gamma * lam * cont * last
        adv[t] = last
    return adv, adv + values


def criterion_met(summary, crit):
    """The stop as truav's learner applies it: the verdict truav.evaluate wrote into the summary
    under the config's dist.stop_at_criterion (truav-eval's own judgement, read as deploy/verdict.py
    reads it), and success at least at its stop_success_rate (the stop's margin over the
    criterion, 0 when none)."""
    return (stats.test_verdict(summary)[0]
            and summary["success_rate"] >= float(crit.get("stop_success_rate", 0)) - 1e-12)


class Controller:
    """The deterministic policy (the means, clipped) as truav.evaluate's callable."""

    def __init__(self, agent, norm):
        self.agent, self.mean, self.std, self.clip, self.enabled = (
            agent, norm.mean.copy(), np.sqrt(norm.var + 1e-8), norm.clip, norm.enabled)

    def __call__(self, obs):
        if self.enabled:
            obs = np.clip((obs - self.mean) / self.std, -self.clip, self.clip)
        with torch.no_grad():
            a = self.agent.actor_mean(torch.as_tensor(obs, dtype=torch.float32))
        return np.clip(a.numpy().astype(np.float64), -1.0, 1.0)


def train(config, out, seconds=0.0, iterations=0, threads=0, test_episodes=1000, test_seed=0,
          log=print):
    cfg = truav.load_config(config)
    learn, crit = cfg["learn"], cfg["dist"]["stop_at_criterion"]
    if threads > 0:
        torch.set_num_threads(threads)
    seed = int(learn["seed"])
    np.random.seed(seed)
    torch.manual_seed(seed)
    n, T = int(learn["num_envs"]), int(learn["steps_per_rollout"])
    total = int(learn["total_iterations"])
    iterations = iterations or total
    batch = n * T
    minibatch = batch // int(learn["num_minibatches"])
    gamma, lam = float(learn["gamma"]), float(learn["gae_lambda"])
    os.makedirs(out, exist_ok=True)

    env = truav.VectorEnv(config, n, seed=seed)
    agent = Agent(learn)
    lr0 = float(learn["learning_rate"])
    optimizer = torch.optim.Adam(agent.parameters(), lr=lr0, eps=float(learn["adam_epsilon"]),
                                 betas=(float(learn["adam_beta1"]), float(learn["adam_beta2"])))
    norm = RunningMeanStd(truav.OBS_DIM, float(learn["observation_clip"]),
                          bool(learn["normalize_observations"]))
    scaler = ReturnScaler(n, gamma, bool(learn["scale_rewards"]))

    obs_buf = np.zeros((T, n, truav.OBS_DIM), np.float32)
    act_buf = np.zeros((T, n, truav.ACT_DIM), np.float32)
    logp_buf, rew_buf, val_buf, fval_buf = (np.zeros((T, n), np.float32) for _ in range(4))
    term_buf, trunc_buf = np.zeros((T, n), bool), np.zeros((T, n), bool)

    t0, c0 = time.perf_counter(), time.process_time()
    raw, _ = env.reset(seed=seed)
    norm.update(raw)
    obs = norm.normalize(raw)
    metrics = open(os.path.join(out, "metrics.csv"), "w", newline="")
    mw = csv.writer(metrics)
    mw.writerow(["iteration", "env_steps", "wall_time_s", "cpu_time_s", "learning_rate", "mean_return",
                 "episodes", "policy_loss", "value_loss", "approx_kl", "clip_fraction"])
    validation = open(os.path.join(out, "validation.csv"), "w", newline="")
    vw = csv.writer(validation)
    vw.writerow(["iteration", "wall_time_s", "check_s", "success_rate", "met"])
    result = {"config": config, "iterations": 0, "env_steps": 0, "criterion": None}
    ep_ret, returns = np.zeros(n), []
    every = int(crit["every_iterations"])
    it = 0
    while it < iterations and (seconds <= 0 or time.perf_counter() - t0 < seconds):
        it += 1
        frac = min(1.0, (it - 1) / total)
        lr = lr0 * (1.0 - frac * (1.0 - float(learn["final_learning_rate_fraction"]))) \
            if learn["anneal_learning_rate"] else lr0
        optimizer.param_groups[0]["lr"] = lr
        returns.clear()
        for t in range(T):
            obs_t = torch.as_tensor(obs, dtype=torch.float32)
            with torch.no_grad():
                action, logp, _, value = agent.get_action_and_value(obs_t)
            obs_buf[t], act_buf[t], logp_buf[t], val_buf[t] = obs, action.numpy(), logp.numpy(), value[:, 0].numpy()
            raw, reward, terminated, truncated, info = env.step(action.numpy().astype(np.float64))
            done = terminated | truncated
            ep_ret += reward
            returns.extend(ep_ret[done].tolist())
            ep_ret[done] = 0.0
            rew_buf[t] = scaler(reward, done)
            term_buf[t], trunc_buf[t] = terminated, truncated
            fval_buf[t] = 0.0
            if truncated.any():
                final = norm.normalize(info["final_obs"][truncated])
                with torch.no_grad():
                    fval_buf[t][truncated] = agent.get_value(torch.as_tensor(final, dtype=torch.float32))[:, 0].numpy()
            norm.update(raw)
            obs = norm.normalize(raw)
        with torch.no_grad():
            next_value = agent.get_value(torch.as_tensor(obs, dtype=torch.float32))[:, 0].numpy()
        adv, ret = gae(rew_buf, val_buf, next_value, fval_buf, term_buf, trunc_buf, gamma, lam)

        b_obs = torch.as_tensor(obs_buf.reshape(batch, -1))
        b_act = torch.as_tensor(act_buf.reshape(batch, -1))
        b_logp = torch.as_tensor(logp_buf.reshape(batch))
        b_adv = torch.as_tensor(adv.reshape(batch))
        b_ret = torch.as_tensor(ret.reshape(batch))
        b_val = torch.as_tensor(val_buf.reshape(batch))
        clip, vclip = float(learn["clip_range"]), float(learn["value_clip_range"])
        stop = False
        clipfracs = []
        for _ in range(int(learn["epochs"])):
            order = np.random.permutation(batch)
            for start in range(0, minibatch * int(learn["num_minibatches"]), minibatch):
                mb = order[start:start + minibatch]
                _, newlogp, entropy, newvalue = agent.get_action_and_value(b_obs[mb], b_act[mb])
                logratio = newlogp - b_logp[mb]
                ratio = logratio.exp()
                with torch.no_grad():
                    approx_kl = ((ratio - 1) - logratio).mean()
                    clipfracs.append(((ratio - 1.0).abs() > clip).float().mean().item())
                mb_adv = b_adv[mb]
                if learn["normalize_advantage"]:
                    mb_adv = (mb_adv - mb_adv.mean()) / (mb_adv.std() + 1e-8)
                pg_loss = torch.max(-mb_adv * ratio, -mb_adv * torch.clamp(ratio, 1 - clip, 1 + clip)).mean()
                newvalue = newvalue.view(-1)
                if vclip > 0:
                    clipped = b_val[mb] + torch.clamp(newvalue - b_val[mb], -vclip, vclip)
                    v_loss = 0.5 * torch.max((newvalue - b_ret[mb]) ** 2, (clipped - b_ret[mb]) ** 2).mean()
                else:
                    v_loss = 0.5 * ((newvalue - b_ret[mb]) ** 2).mean()
                loss = pg_loss - float(learn["entropy_coef"]) * entropy.mean() + float(learn["value_coef"]) * v_loss
                optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), float(learn["max_grad_norm"]))
                optimizer.step()
                if float(learn["target_kl"]) > 0 and approx_kl > float(learn["target_kl"]):
                    stop = True
                    break
            if stop:
                break
        wall = time.perf_counter() - t0
        mw.writerow([it, it * batch, f"{wall:.3f}", f"{time.process_time() - c0:.3f}", f"{lr:.6g}",
                     f"{np.mean(returns):.4f}" if returns else "", len(returns),
                     f"{pg_loss.item():.6g}", f"{v_loss.item():.6g}", f"{approx_kl.item():.6g}",
                     f"{np.mean(clipfracs):.4f}"])
        metrics.flush()
        result.update(iterations=it, env_steps=it * batch, wall_time_s=wall)
        if every > 0 and it % every == 0:
            c0 = time.perf_counter()
            summary = truav.evaluate(Controller(agent, norm), config, episodes=int(crit["episodes"]),
                                     seed=int(crit["seed"]), batch=250)
            met = criterion_met(summary, crit)
            wall = time.perf_counter() - t0
            vw.writerow([it, f"{wall:.3f}", f"{time.perf_counter() - c0:.3f}",
                         f"{summary['success_rate']:.4f}", int(met)])
            validation.flush()
            log(f"[torch-ppo] iteration {it}, {wall:.0f} s: validation success "
                f"{100 * summary['success_rate']:.1f} %{' (criterion met)' if met else ''}")
            if met:
                result["criterion"] = {"iteration": it, "wall_time_s": wall, "env_steps": it * batch}
                break
    result["wall_time_s"] = time.perf_counter() - t0
    result["cpu_time_s"] = time.process_time() - c0  # of every thread of this process
    metrics.close()
    validation.close()
    torch.save({"agent": agent.state_dict(), "obs_mean": norm.mean, "obs_var": norm.var},
               os.path.join(out, "agent.pt"))
    summary = truav.evaluate(Controller(agent, norm), config, episodes=test_episodes, seed=test_seed,
                             batch=250)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    result["test"] = {"episodes": summary["episodes"], "seed": test_seed,
                      "success_rate": summary["success_rate"]}
    with open(os.path.join(out, "result.json"), "w") as f:
        json.dump(result, f, indent=2)
    log(f"[torch-ppo] {result['iterations']} iterations, {result['env_steps']} env steps in "
        f"{result['wall_time_s']:.0f} s; test success {100 * summary['success_rate']:.1f} % "
        f"({summary['episodes']} starts, seed {test_seed})")
    return result


def main(argv=None):
    ap = argparse.ArgumentParser(description="PyTorch PPO on truav.VectorEnv (the peer)")
    ap.add_argument("--config", required=True, help="run config (its sim, learn and dist sections)")
    ap.add_argument("--out", required=True, help="output directory (created; files replaced)")
    ap.add_argument("--seconds", type=float, default=0.0, help="wall-time limit (0: none)")
    ap.add_argument("--iterations", type=int, default=0, help="iteration limit (0: learn.total_iterations)")
    ap.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    ap.add_argument("--test-episodes", type=int, default=1000)
    ap.add_argument("--test-seed", type=int, default=0)
    a = ap.parse_args(argv)
    if a.seconds < 0 or a.iterations < 0 or a.threads < 0 or a.test_episodes < 1 or a.test_seed < 0:
        ap.error("--seconds, --iterations, --threads and --test-seed must be >= 0, --test-episodes >= 1")
    train(a.config, a.out, a.seconds, a.iterations, a.threads, a.test_episodes, a.test_seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())
