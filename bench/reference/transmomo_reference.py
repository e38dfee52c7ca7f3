#!/usr/bin/env python3
# The TransMoMo network, its retarget call and its training step in eager PyTorch: the reference
# half of the side-by-side comparison (scripts/bench/bench-compare.sh; our half is
# bench/compare_main.cc). Written by us from ../shared/notes/model-reference.md: §2 (the layers,
# the initialisation), §3 (the training step: dis_update then ae_update, the paper's losses, Adam,
# StepLR), §4.1 (the official retarget call, infer_pair.py: numpy pre-processing of both clips,
# cross2d(source, target, source), numpy post-processing). It reproduces the work of the authors'
# code, not its file layout; it needs Debian's python3-torch and python3-numpy only.
#
# Usage: transmomo_reference.py --inputs=FILE [--frames=64,256,...] [--threads=1,2] [protocol]
# FILE is written by `transmomo-bench-compare --write_inputs=FILE`, so both sides time the same
# clips and batches. Prints one JSON object. The timing protocol is the one of compare_main.cc.
import argparse
import json
import math
import os
import platform
import random
import statistics
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

NUM_JOINTS = 15
STRUCTURE_CHANNELS = 28   # body/view encoders read the 14 joints, not the velocity
K_VIEWS = 3               # rotations per training step
# Loss weights of configs/transmomo.yaml (§3.3); trans_gan_ls_w = 0 there.
WEIGHTS = dict(recon_x=10.0, cross_x=4.0, inv_v_ls=2.0, inv_m_ls=2.0, inv_b_trans=2.0,
               inv_m_trans=2.0, trans_gan=2.0, triplet_b=10.0, triplet_v=10.0)
EXPECTED_PARAMETERS = {"autoencoder": 1513365, "discriminator": 163233}  # §2's table


# ----------------------------------------------------------------------------------------------
# Network (§2). Pad = ReflectionPad1d, LReLU = LeakyReLU(0.2), no normalization layers.

def strided_encoder(channels):
    """3 x [Pad(3), Conv(k8, s2), LReLU]: the motion encoder and the discriminator's body."""
    layers = []
    for i in range(len(channels) - 1):
        layers += [nn.ReflectionPad1d(3), nn.Conv1d(channels[i], channels[i + 1], 8, stride=2),
                   nn.LeakyReLU(0.2)]
    return nn.Sequential(*layers)


class StaticEncoder(nn.Module):
    """3 x [Pad(2), Conv(k7, s1), LReLU, Pool(2, 2)] on the first 28 channels, then a global
    pool over time: the body (average) and view (max) encoders."""

    def __init__(self, channels, average):
        super().__init__()
        pool = nn.AvgPool1d if average else nn.MaxPool1d
        layers = []
        for i in range(len(channels) - 1):
            layers += [nn.ReflectionPad1d(2), nn.Conv1d(channels[i], channels[i + 1], 7),
                       nn.LeakyReLU(0.2), pool(kernel_size=2, stride=2)]
        self.model = nn.Sequential(*layers)
        self.global_pool = F.avg_pool1d if average else F.max_pool1d

    def forward(self, x):
        seq = self.model(x[:, :STRUCTURE_CHANNELS, :])
        return self.global_pool(seq, seq.size(-1)), seq  # [B, C, 1], [B, C, T']


class Decoder(nn.Module):
    """3 x [Upsample(x2 nearest), Pad(3), Conv(k7)], channels 392-256-128-45; Dropout(0.2) and
    LReLU after the first two convolutions, the last one linear."""

    def __init__(self, channels=(392, 256, 128, 45)):
        super().__init__()
        layers = []
        for i in range(len(channels) - 1):
            layers += [nn.Upsample(scale_factor=2, mode="nearest"), nn.ReflectionPad1d(3),
                       nn.Conv1d(channels[i], channels[i + 1], 7)]
            if i < len(channels) - 2:
                layers += [nn.Dropout(p=0.2), nn.LeakyReLU(0.2)]
        self.model = nn.Sequential(*layers)

    def forward(self, x):
        return self.model(x)


class AutoEncoder(nn.Module):
    def __init__(self):
        super().__init__()
        self.motion_encoder = strided_encoder([30, 64, 128, 128])
        self.body_encoder = StaticEncoder([STRUCTURE_CHANNELS, 64, 128, 256], average=True)
        self.view_encoder = StaticEncoder([STRUCTURE_CHANNELS, 64, 32, 8], average=False)
        self.decoder = Decoder()

    def encode_motion(self, x):
        return self.motion_encoder(x)  # [B, 128, T/8]

    def encode_body(self, x):
        return self.body_encoder(x)

    def encode_view(self, x):
        return self.view_encoder(x)

    def decode(self, motion, body, view):
        length = motion.size(-1)
        if body.size(-1) == 1:
            body = body.repeat(1, 1, length)
        if view.size(-1) == 1:
            view = view.repeat(1, 1, length)
        return self.decoder(torch.cat([motion, body, view], dim=1))  # [B, 45, T]

    def cross2d(self, x_motion, x_body, x_view):
        """Motion of x_motion, body of x_body, view of x_view, decoded and projected (depth
        dropped): [B, 30, T]."""
        out = self.decode(self.encode_motion(x_motion), self.encode_body(x_body)[0],
                          self.encode_view(x_view)[0])
        b, c, t = out.size()
        return out.view(b, c // 3, 3, t)[:, :, [0, 2], :].reshape(b, 2 * (c // 3), t)


class Discriminator(nn.Module):
    """Temporal patch discriminator: [B, 30, T] -> logits [B, T/8, 1]."""

    def __init__(self):
        super().__init__()
        self.encoder = strided_encoder([30, 64, 96, 128])
        self.linear = nn.Linear(128, 1)

    def forward(self, x):
        return self.linear(self.encoder(x).permute(0, 2, 1))


def init_weights(module, gaussian):
    """weights_init('kaiming') (fan-in, a = 0) or weights_init('gaussian') (N(0, 0.02)) of every
    Conv/Linear weight, zero biases (§2)."""
    for m in module.modules():
        if isinstance(m, (nn.Conv1d, nn.Linear)):
            if gaussian:
                nn.init.normal_(m.weight, 0.0, 0.02)
            else:
                nn.init.kaiming_normal_(m.weight, a=0, mode="fan_in")
            nn.init.zeros_(m.bias)


def count_parameters(module):
    return sum(p.numel() for p in module.parameters())


# ----------------------------------------------------------------------------------------------
# Learning space <-> world space in torch, as the training transformation uses them (§3.2).

def globalize(motion):
    """[B, 15, D, T] local (14 hip-relative joints + velocity) -> 15 world joints, the hip path
    integrated from 0 frame by frame, as the official torch code does (a per-frame loop)."""
    out = torch.zeros_like(motion)
    out[:, :8] = motion[:, :8]
    out[:, 9:] = motion[:, 8:-1]
    velocity = motion[:, -1:, :, :]
    centers = torch.zeros_like(velocity)
    displacement = torch.zeros_like(velocity[:, :, :, 0])
    for t in range(motion.size(3)):
        displacement = displacement + velocity[:, :, :, t]
        centers[:, :, :, t] = displacement
    return out + centers


def restore_world_space(x3d, mean3, std3):
    b, c, t = x3d.size()
    motion = x3d.view(b, NUM_JOINTS, 3, t) * std3.view(1, NUM_JOINTS, 3, 1) + \
        mean3.view(1, NUM_JOINTS, 3, 1)
    return globalize(motion)


def to_learning_space(motion, mean2, std2):
    """[N, 15, 2, T] world joints -> localized (velocity appended), standardized [N, 30, T]."""
    n, j, d, t = motion.size()
    centers = motion[:, 8:9, :, :]
    local = motion - centers
    velocity = F.pad(centers[:, :, :, 1:] - centers[:, :, :, :-1], [1, 0], "constant", 0.0)
    local = torch.cat([local[:, :8], local[:, 9:], velocity], dim=1)
    local = (local - mean2.view(1, j, d, 1)) / std2.view(1, j, d, 1)
    return local.view(n, j * d, t)


def body_basis(world):
    """Per-sequence facing basis [B, 3, 3] (axes as columns) from the shoulders and hips (§1.3)."""
    horizontal = (world[:, 2] - world[:, 5] + world[:, 9] - world[:, 12]) / 2  # [B, 3, T]
    horizontal = horizontal.mean(dim=-1)
    horizontal = horizontal / horizontal.norm(dim=-1, keepdim=True)
    up = torch.tensor([0.0, 0.0, 1.0], dtype=world.dtype).unsqueeze(0).repeat(world.size(0), 1)
    depth = torch.cross(horizontal, up, dim=-1)
    depth = depth / depth.norm(dim=-1, keepdim=True)
    across = torch.cross(depth, up, dim=-1)
    return torch.stack([across, depth, up], dim=2).detach()


def rotate_basis(basis, angles):
    """Rodrigues' rotation about the basis' first row by angle component 0, then the vertical
    rotation by component 2 (§3.2): basis [B, 3, 3], angles [1, K, 1, 3] -> [B, K, 1, 3, 3]."""
    cos, sin = torch.cos(angles), torch.sin(angles)
    cx, cz, sx, sz = cos[..., 0], cos[..., 2], sin[..., 0], sin[..., 2]  # [1, K, 1]
    axis = basis[:, 0, :]
    zero = torch.zeros_like(axis[:, 0])
    cross_matrix = torch.stack([torch.stack([zero, -axis[:, 2], axis[:, 1]], dim=1),
                                torch.stack([axis[:, 2], zero, -axis[:, 0]], dim=1),
                                torch.stack([-axis[:, 1], axis[:, 0], zero], dim=1)], dim=1)
    outer = torch.matmul(axis.unsqueeze(-1), axis.unsqueeze(-2))
    eye = torch.eye(3, dtype=basis.dtype).view(1, 1, 1, 3, 3)
    rot_x = cx[..., None, None] * eye + sx[..., None, None] * cross_matrix[:, None, None] + \
        (1.0 - cx)[..., None, None] * outer[:, None, None]
    o, i = torch.zeros_like(cz), torch.ones_like(cz)
    rot_z = torch.stack([torch.stack([cz, sz, o], dim=3), torch.stack([-sz, cz, o], dim=3),
                         torch.stack([o, o, i], dim=3)], dim=3)
    return basis[:, None, None] @ rot_x.transpose(-1, -2) @ rot_z


def rotate_and_project_learning(x3d, mean3, std3, mean2, std2, angles=None):
    """Decoder output [B, 45, T] -> 2D learning space: [B, 30, T] (angles None: depth dropped) or
    [B*K, 30, T] (each sequence seen at the K angles, batch-major)."""
    world = restore_world_space(x3d, mean3, std3)  # [B, 15, 3, T]
    b, j, _, t = world.size()
    if angles is None:
        projected = world[:, :, [0, 2], :]
    else:
        k = angles.size(1)
        basis = rotate_basis(body_basis(world), angles)[:, :, :, [0, 2], :]  # [B, K, 1, 2, 3]
        joints = world.unsqueeze(1).repeat(1, k, 1, 1, 1).permute(0, 1, 4, 3, 2)  # [B,K,T,3,J]
        projected = (basis @ joints).permute(0, 1, 4, 3, 2).reshape(b * k, j, 2, t)
    return to_learning_space(projected, mean2, std2)


# ----------------------------------------------------------------------------------------------
# Losses (§3.3).

def l1(a, b):
    return torch.mean(torch.abs(a - b))


def temporal_cosine(a, b):
    """[B, C, T] x [B, C, T] -> [B, T, T] cosine similarity between every pair of steps."""
    t = a.size(2)
    return F.cosine_similarity(a.unsqueeze(3).repeat(1, 1, 1, t), b.unsqueeze(2).repeat(1, 1, t, 1),
                               dim=1)


def triplet_margin_loss(a, b, neg_range=(0.0, 0.5), margin=0.2):
    """The temporal triplet loss with the 2021-03 fix (S_bb = cos(b, b))."""
    batch, _, t = a.size()
    n_neg = int(round(neg_range[1] * t * t))
    n_discard = int(round(neg_range[0] * t * t))
    s_aa, s_bb, s_ab = temporal_cosine(a, a), temporal_cosine(b, b), temporal_cosine(a, b)
    diff = torch.cat([(s_ab - s_aa).reshape(batch, -1),
                      (s_ab.transpose(1, 2) - s_bb).reshape(batch, -1)], dim=0)
    diff = diff.topk(n_neg, dim=-1, sorted=True)[0][:, n_discard:]
    return (diff + margin).clamp(min=0.0).mean()


def lsgan_dis_loss(disc, fake, real):
    return torch.mean(disc(fake) ** 2) + torch.mean((disc(real) - 1) ** 2)


def lsgan_gen_loss(disc, fake):
    return torch.mean((disc(fake) - 1) ** 2)


# ----------------------------------------------------------------------------------------------
# The training step (§3.3, §3.4): dis_update, then ae_update, then both StepLR schedulers.

class ReferenceTrainer:
    def __init__(self, ae, disc, mean2, std2):
        self.ae, self.disc = ae, disc
        self.mean2, self.std2 = mean2, std2
        self.mean3 = torch.stack([mean2[:, 0], mean2[:, 0], mean2[:, 1]], dim=1)
        self.std3 = torch.stack([std2[:, 0], std2[:, 0], std2[:, 1]], dim=1)
        adam = dict(lr=2e-4, betas=(0.5, 0.999), weight_decay=1e-4)
        self.ae_opt = torch.optim.Adam(ae.parameters(), **adam)
        self.dis_opt = torch.optim.Adam(disc.parameters(), **adam)
        self.ae_sched = torch.optim.lr_scheduler.StepLR(self.ae_opt, step_size=20000, gamma=0.5)
        self.dis_sched = torch.optim.lr_scheduler.StepLR(self.dis_opt, step_size=20000, gamma=0.5)
        self.angle_unit = math.pi / (K_VIEWS + 1)
        # rotation_axes [0, 0, 1]: K angle triples (0, 0, k * unit).
        self.base_angles = torch.tensor([[0.0, 0.0, (k + 1) * self.angle_unit]
                                         for k in range(K_VIEWS)])
        self.axes = torch.tensor([0.0, 0.0, 1.0])

    def sample_angles(self):
        chosen = self.base_angles[random.sample(range(K_VIEWS), K_VIEWS)].clone()
        chosen += self.angle_unit * self.axes * torch.randn([3])  # one offset for all K
        return chosen.unsqueeze(0).unsqueeze(2)  # [1, K, 1, 3]

    def project(self, x3d, angles=None):
        return rotate_and_project_learning(x3d, self.mean3, self.std3, self.mean2, self.std2,
                                           angles)

    def encode(self, x):
        body, body_seq = self.ae.encode_body(x)
        view, view_seq = self.ae.encode_view(x)
        return self.ae.encode_motion(x), body, body_seq, view, view_seq

    def dis_update(self, x, xs):
        self.dis_opt.zero_grad()
        m, b, _, v, _ = self.encode(x)
        self.encode(xs)  # computed and unused by the official code (trans_gan_ls_w = 0)
        fake = self.project(self.ae.decode(m, b, v), self.sample_angles())
        real = x.repeat_interleave(K_VIEWS, dim=0)
        loss = WEIGHTS["trans_gan"] * lsgan_dis_loss(self.disc, fake.detach(), real)
        loss.backward()
        self.dis_opt.step()
        return loss.item()

    def ae_update(self, x, xs):
        w = WEIGHTS
        self.ae_opt.zero_grad()
        m, b, b_seq, v, v_seq = self.encode(x)
        ms, bs, bs_seq, vs, _ = self.encode(xs)
        loss_inv_v_ls = l1(v, vs)
        loss_inv_m_ls = l1(m, ms)
        loss_triplet_b = triplet_margin_loss(b_seq, bs_seq)
        x_recon3d = self.ae.decode(m, b, v)
        xs_recon3d = self.ae.decode(ms, bs, vs)
        loss_recon = 0.5 * l1(self.project(x_recon3d), x) + 0.5 * l1(self.project(xs_recon3d), xs)
        loss_cross = 0.5 * l1(self.project(self.ae.decode(m, bs, vs)), xs) + \
            0.5 * l1(self.project(self.ae.decode(ms, b, v)), x)
        angles = self.sample_angles()
        x_trans = self.project(x_recon3d, angles)
        xs_trans = self.project(xs_recon3d, angles)
        loss_gan = lsgan_gen_loss(self.disc, x_trans)
        m_trans = self.ae.encode_motion(x_trans)
        b_trans, _ = self.ae.encode_body(x_trans)
        _, v_trans_seq = self.ae.encode_view(x_trans)
        ms_trans = self.ae.encode_motion(xs_trans)
        bs_trans, _ = self.ae.encode_body(xs_trans)
        rep = lambda t: t.repeat_interleave(K_VIEWS, dim=0)
        loss_inv_m_trans = 0.5 * l1(m_trans, rep(m)) + 0.5 * l1(ms_trans, rep(ms))
        loss_inv_b_trans = 0.5 * l1(b_trans, rep(b)) + 0.5 * l1(bs_trans, rep(bs))
        loss_triplet_v = triplet_margin_loss(rep(v_seq), v_trans_seq)
        total = (w["recon_x"] * loss_recon + w["cross_x"] * loss_cross +
                 w["inv_v_ls"] * loss_inv_v_ls + w["inv_m_ls"] * loss_inv_m_ls +
                 w["inv_b_trans"] * loss_inv_b_trans + w["inv_m_trans"] * loss_inv_m_trans +
                 w["trans_gan"] * loss_gan + w["triplet_b"] * loss_triplet_b +
                 w["triplet_v"] * loss_triplet_v)
        total.backward()
        self.ae_opt.step()
        return total.item()

    def step(self, x, xs):
        self.ae.train()
        self.disc.train()
        dis = self.dis_update(x, xs)
        ae = self.ae_update(x, xs)
        self.ae_sched.step()
        self.dis_sched.step()
        return dis, ae


# ----------------------------------------------------------------------------------------------
# The official retarget call (§4.1, infer_pair.py) with its numpy pre- and post-processing.

def preprocess_test(motion, mean2, std2, unit):
    """[15, 2, T] pixels -> standardized learning space [15, 2, T] and the first-frame hip."""
    motion = motion * unit
    motion[1, :, :] = (motion[2, :, :] + motion[5, :, :]) / 2
    motion[8, :, :] = (motion[9, :, :] + motion[12, :, :]) / 2
    start = motion[8, :, 0]
    centers = motion[8, :, :]
    motion = motion - centers
    velocity = np.c_[np.zeros((2, 1)), centers[:, 1:] - centers[:, :-1]].reshape(1, 2, -1)
    motion = np.r_[motion[:8], motion[9:], velocity]
    return (motion - mean2[:, :, np.newaxis]) / std2[:, :, np.newaxis], start


def postprocess(out, mean2, std2, start):
    """Network output [1, 30, T] -> [15, 2, T] (de-standardized, hip re-inserted, the hip path
    integrated from `start` frame by frame, as the official numpy code does; unit 1)."""
    motion = out.detach().cpu().numpy()[0].reshape(-1, 2, out.shape[-1])
    motion = motion * std2[:, :, np.newaxis] + mean2[:, :, np.newaxis]
    velocity = motion[-1].copy()
    joints = np.r_[motion[:8], np.zeros((1, 2, motion.shape[-1])), motion[8:-1]]
    centers = np.zeros_like(velocity)
    total = 0
    for i in range(motion.shape[-1]):
        total += velocity[:, i]
        centers[:, i] = total
    centers += start.reshape([2, 1])
    return joints + centers.reshape((1, 2, -1))


# ----------------------------------------------------------------------------------------------
# Inputs, timing, facts.

SAFETENSORS_DTYPES = {"F32": np.float32, "F64": np.float64, "I64": np.int64, "I32": np.int32,
                      "U8": np.uint8}


def read_safetensors(path):
    with open(path, "rb") as f:
        data = f.read()
    n = int.from_bytes(data[:8], "little")
    header = json.loads(data[8:8 + n])
    metadata = header.pop("__metadata__", {})
    tensors = {}
    for name, info in header.items():
        begin, end = info["data_offsets"]
        dtype = SAFETENSORS_DTYPES[info["dtype"]]
        count = (end - begin) // np.dtype(dtype).itemsize
        array = np.frombuffer(data, dtype=dtype, count=count, offset=8 + n + begin)
        tensors[name] = array.reshape(info["shape"]).copy()
    return tensors, metadata


def time_calls(fn, warmup, min_reps, max_reps, min_time_s):
    """The protocol of compare_main.cc: `warmup` untimed calls, then timed calls until at least
    min_reps calls and min_time_s seconds (at most max_reps)."""
    for _ in range(warmup):
        fn()
    times = []
    begin = time.perf_counter()
    while len(times) < max(1, max_reps) and (
            len(times) < max(1, min_reps) or time.perf_counter() - begin < min_time_s):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000.0)
    return {"median_ms": statistics.median(times), "min_ms": min(times), "reps": len(times)}


def native_libraries():
    """The shared objects that decide the kernels, as mapped by this process (resolved paths)."""
    wanted = ("libtorch_cpu", "libc10.", "libdnnl", "libmkl", "libblas", "libopenblas",
              "liblapack", "libgomp", "libiomp")
    paths = set()
    with open("/proc/self/maps") as maps:
        for line in maps:
            slash = line.find("/")
            if slash < 0:
                continue
            path = line[slash:].strip()
            if os.path.basename(path).startswith(wanted):
                paths.add(path)
    return sorted(paths)


def int_list(text):
    values = [int(v) for v in text.split(",") if v]
    if not values or any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError("expected positive integers, comma-separated")
    return values


def parse_args():
    p = argparse.ArgumentParser(description="The TransMoMo reference timings (JSON).")
    p.add_argument("--inputs", required=True, help="written by transmomo-bench-compare")
    p.add_argument("--frames", type=int_list, default=[64, 256, 1024, 4096])
    p.add_argument("--threads", type=int_list, default=[1, 2])
    # The batch sizes come from --inputs; the flags are accepted so both sides take one list.
    p.add_argument("--batch", type=int, default=64)
    p.add_argument("--train_batch", type=int, default=64)
    p.add_argument("--train_threads", type=int, default=2)
    p.add_argument("--warmup", type=int, default=3)
    p.add_argument("--min_reps", type=int, default=10)
    p.add_argument("--max_reps", type=int, default=200)
    p.add_argument("--min_time_s", type=float, default=1.0)
    p.add_argument("--train_warmup", type=int, default=1)
    p.add_argument("--train_reps", type=int, default=5)
    p.add_argument("--flush_denormal", action="store_true")
    return p.parse_args()


def main():
    args = parse_args()
    torch.set_num_interop_threads(1)
    flush_ok = torch.set_flush_denormal(args.flush_denormal)
    torch.manual_seed(123)  # as lib/network.py at import
    random.seed(123)
    tensors, metadata = read_safetensors(args.inputs)

    def need(key):
        if key not in tensors:
            sys.exit("transmomo_reference: %s has no '%s' (write it with the same --frames)"
                     % (args.inputs, key))
        return tensors[key]

    ae, disc = AutoEncoder(), Discriminator()
    init_weights(ae, gaussian=False)
    init_weights(disc, gaussian=True)
    params = {"autoencoder": count_parameters(ae), "discriminator": count_parameters(disc)}
    if params != EXPECTED_PARAMETERS:
        sys.exit("transmomo_reference: parameter counts %s differ from model-reference.md §2 %s"
                 % (params, EXPECTED_PARAMETERS))
    protocol = dict(warmup=args.warmup, min_reps=args.min_reps, max_reps=args.max_reps,
                    min_time_s=args.min_time_s)

    out = {
        "implementation": "reference: eager PyTorch (bench/reference/transmomo_reference.py), "
                          "written from ../shared/notes/model-reference.md §2-§4",
        "what": {
            "retarget_ms": "the official retarget call (infer_pair.py, §4.1): numpy "
                           "preprocess_test of source and target pixels [15,2,T] (unit 512 / "
                           "video height, neck/mid-hip midpoints, localization, standardization), "
                           "cross2d(source, target, source) = motion encoder(source) + body "
                           "encoder(target) + view encoder(source) + decoder + drop depth, "
                           "numpy postprocess (de-standardization, hip re-inserted, per-frame "
                           "velocity integration); batch 1, eval(), torch.no_grad(); one pass at "
                           "every T (the official code never windows)",
            "retarget_network_ms": "cross2d(source, target, source) alone on prepared "
                                   "learning-space tensors [1,30,T] (the §6 measurement)",
            "batch_throughput": "cross2d(source, target, source) on [B,30,T], eval(), "
                                "torch.no_grad(); sequences/s = B / time of one call",
            "train_step_ms": "dis_update + ae_update + both StepLR steps (§3.3-3.4) on x, x' "
                             "[B,30,64], train mode (dropout on), K = 3 rotations, the paper's "
                             "losses with the configs/transmomo.yaml weights, Adam",
        },
        "parameters": params,
        "torch": {
            "version": torch.__version__,
            "parallel_info": torch.__config__.parallel_info(),
            "config": torch.__config__.show(),
            "mkldnn_enabled": bool(torch.backends.mkldnn.enabled),
            "num_interop_threads": torch.get_num_interop_threads(),
            "flush_denormal": bool(args.flush_denormal and flush_ok),
            "python": platform.python_version(),
            "numpy": np.__version__,
        },
    }

    # Retarget, batch 1: the full official call, and the network alone.
    ae.eval()
    height = float(metadata.get("video_height", "720"))
    unit = 512.0 / height  # pad_to_height(512, height, width)
    mean2 = need("retarget.stats.mean").astype(np.float32)
    std2 = need("retarget.stats.std").astype(np.float32)
    full, network = {}, {}
    for n in args.threads:
        torch.set_num_threads(n)
        full_n, network_n = {}, {}
        for t in args.frames:
            # Ours stores clips as [T, 15, 2]; the official files are [15, 2, T].
            src = np.ascontiguousarray(need("retarget.source.T%d" % t).transpose(1, 2, 0))
            tgt = np.ascontiguousarray(need("retarget.target.T%d" % t).transpose(1, 2, 0))

            def call_full():
                x_src, start = preprocess_test(src, mean2, std2, unit)
                x_tgt, _ = preprocess_test(tgt, mean2, std2, unit)
                x_src = torch.from_numpy(x_src.reshape((1, -1, t))).float()
                x_tgt = torch.from_numpy(x_tgt.reshape((1, -1, t))).float()
                with torch.no_grad():
                    y = ae.cross2d(x_src, x_tgt, x_src)
                result = postprocess(y, mean2, std2, start)
                assert result.shape == (NUM_JOINTS, 2, t)

            x_src = torch.from_numpy(preprocess_test(src, mean2, std2, unit)[0].reshape(1, -1, t)).float()
            x_tgt = torch.from_numpy(preprocess_test(tgt, mean2, std2, unit)[0].reshape(1, -1, t)).float()

            def call_network():
                with torch.no_grad():
                    ae.cross2d(x_src, x_tgt, x_src)

            full_n["T=%d" % t] = time_calls(call_full, **protocol)
            network_n["T=%d" % t] = time_calls(call_network, **protocol)
        full["threads=%d" % n] = full_n
        network["threads=%d" % n] = network_n
    out["retarget_ms"] = full
    out["retarget_network_ms"] = network

    # Throughput: one batched cross2d.
    source = torch.from_numpy(need("batch.source"))
    target = torch.from_numpy(need("batch.target"))
    throughput = {"batch": int(source.size(0)), "T": int(source.size(2))}
    for n in args.threads:
        torch.set_num_threads(n)

        def call_batch():
            with torch.no_grad():
                ae.cross2d(source, target, source)

        timing = time_calls(call_batch, **protocol)
        timing["seq_per_s"] = 1000.0 * source.size(0) / timing["median_ms"]
        timing["seq_per_s_best"] = 1000.0 * source.size(0) / timing["min_ms"]
        throughput["threads=%d" % n] = timing
    out["batch_throughput"] = throughput

    # Training step.
    torch.set_num_threads(args.train_threads)
    x = torch.from_numpy(need("train.x"))
    xs = torch.from_numpy(need("train.xs"))
    trainer = ReferenceTrainer(ae, disc, torch.from_numpy(need("train.stats.mean")),
                               torch.from_numpy(need("train.stats.std")))
    timing = time_calls(lambda: trainer.step(x, xs), warmup=args.train_warmup,
                        min_reps=args.train_reps, max_reps=args.train_reps, min_time_s=0.0)
    timing.update({"batch": int(x.size(0)), "T": int(x.size(2)), "threads": args.train_threads})
    out["train_step_ms"] = timing
    out["native_libraries"] = native_libraries()
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
