#!/usr/bin/python3
"""PyTorch prototype of CSG-TL's pair terms on exactly the features libcsg builds.

A pairwise scorer (no message passing) trained on the examples of `csg-train --dump DIR
--dump-only`, to compare, quickly and on validation data only, the ways the target's commonsense
can enter the link head (docs/results.md, "Commonsense that transfers: the prototype study"):

  z_i = MLP([T x_t, I x_i, T x_t * I x_i, a_i, p_i]) + (B_t x_t)·(B_i x_i)/sqrt(R) + w·p_i

x_t the target row [x_cat, x_loc, x_usage], x_i the item's, a_i its map attributes, p_i the pair
columns (pair priors, then the knowledge-match features). Loss: the listwise term plus 0.3 × the
positive-weighted BCE, as csg-train. Variants switch parts off (--no-knowledge, --no-priors,
--category-only, --no-text) or blur the target's category per graph and epoch
(--category-dropout P: x_cat zeroed, priors of an unseen category, as csg-train does).

Held-out categories (--fold K --folds N): target categories whose SHA-1 falls in fold K are left
out of training, and their validation graphs are scored with the priors of an unseen category
(what a held-out category sees once its counts are out of the tables); top-3 is reported for them
and for the seen categories apart.

Reported per validation set: procthor / ithor (Eq. 1 links: top-1, top-3, AP), housekeep (the
val houses' placements: all objects and the votes' val objects), orm (Housekeep's ORR protocol:
the mean AP over (object, room type) pairs = mAP).

  /usr/bin/python3 scripts/prototype/pairwise.py DUMP_DIR [--votes orm_votes_trainval.json] [options]
"""
import argparse
import hashlib
import json
import math
import os
import sys

import numpy as np
import torch


def load(dir_, split):
    g = lambda n: np.load(os.path.join(dir_, f"{split}_{n}.npy"))
    return {k: g(k) for k in ("graph", "weight", "xt", "xt_blur", "node", "attr", "pair", "pair_blur", "label")}


def source_of(name):
    if name.startswith("orm-"):
        return "orm"
    if name.startswith("FloorPlan"):
        return "ithor"
    if name.split("/")[0] in ("Benevolence_2", "Pomaria_0", "Pomaria_2", "Ihlen_1", "Merom_1"):
        return "housekeep"
    return "procthor"


def fold_of(category, folds):
    return int(hashlib.sha1(category.encode()).hexdigest(), 16) % folds


class Pairwise(torch.nn.Module):
    def __init__(self, F, A, P, d=64, hidden=64, rank=32):
        super().__init__()
        self.T = torch.nn.Linear(F, d)
        self.I = torch.nn.Linear(F, d)
        self.h = torch.nn.Linear(3 * d + A + P, hidden)
        self.o = torch.nn.Linear(hidden, 1)
        self.Bt = torch.nn.Linear(F, rank, bias=False)
        self.Bi = torch.nn.Linear(F, rank, bias=False)
        self.w = torch.nn.Linear(P, 1, bias=False) if P else None
        self.rank = rank

    def forward(self, xt, gid, nodes, nid, a, p, drop=0.0):
        """xt: the graphs' target rows (B x F), gid: each pair's graph, nodes: the distinct item rows,
        nid: each pair's row of nodes. Per-graph and per-node projections are computed once."""
        t, i = self.T(xt)[gid], self.I(nodes)[nid]
        parts = [t, i, t * i, a] + ([p] if p.shape[1] else [])
        h = torch.relu(self.h(torch.cat(parts, 1)))
        if drop > 0 and self.training:
            h = torch.nn.functional.dropout(h, drop)
        z = self.o(h).squeeze(1) + (self.Bt(xt)[gid] * self.Bi(nodes)[nid]).sum(1) / math.sqrt(self.rank)
        if self.w is not None:
            z = z + self.w(p).squeeze(1)
        return z


def segment_logsoftmax(z, gid, G):
    mx = torch.full((G,), -1e30).scatter_reduce(0, gid, z.detach(), "amax", include_self=True)
    e = torch.exp(z - mx[gid])
    s = torch.zeros(G).index_add_(0, gid, e)
    return z - mx[gid] - torch.log(s[gid])


def ranking(z, y, off, n):
    """top-1, top-3, AP of one graph (continuous scores: no ties)."""
    order = np.argsort(-z[off:off + n], kind="stable")
    yy = y[off:off + n][order] > 0.5
    if not yy.any():
        return None
    hits = np.cumsum(yy)
    ap = float((hits[yy] / (np.nonzero(yy)[0] + 1)).mean())
    return float(yy[0]), float(yy[:3].any()), ap


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dump")
    ap.add_argument("--votes", help="orm_votes_trainval.json: its val objects make the housekeep 'val objects' row")
    ap.add_argument("--epochs", type=int, default=8)
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--category-dropout", type=float, default=0.0, help="zero x_cat with this probability")
    ap.add_argument("--prior-dropout", type=float, default=0.0, help="unseen priors with this probability")
    ap.add_argument("--dropout", type=float, default=0.2)
    ap.add_argument("--no-knowledge", action="store_true", help="drop the knowledge-match columns")
    ap.add_argument("--no-priors", action="store_true", help="drop the prior columns")
    ap.add_argument("--category-only", action="store_true", help="x = x_cat only (the no-commonsense ablation)")
    ap.add_argument("--no-text", action="store_true", help="zero x_loc and x_usage of the target")
    ap.add_argument("--knowledge-cols", type=int, default=6, help="K, the last K pair columns")
    ap.add_argument("--source-weight", action="append", default=[], help="NAME=W")
    ap.add_argument("--fold", type=int, default=-1)
    ap.add_argument("--folds", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    torch.manual_seed(a.seed)
    np.random.seed(a.seed)
    torch.set_num_threads(a.threads)
    meta = json.load(open(os.path.join(a.dump, "meta.json")))
    nodes = np.load(os.path.join(a.dump, "nodes.npy"))
    tr, va = load(a.dump, "train"), load(a.dump, "val")
    F, K = meta["node_features"], a.knowledge_cols
    P = meta["pair_priors"]
    d = F // 3

    def columns(pair):
        keep = list(range(P))
        if a.no_knowledge:
            keep = [c for c in keep if c < P - K]
        if a.no_priors:
            keep = [c for c in keep if c >= P - K]
        return pair[:, keep]

    def rows(x, target):
        x = x.copy()
        if a.category_only:
            x[:, d:] = 0
        elif a.no_text and target:
            x[:, d:] = 0
        return x

    weights = {s.split("=")[0]: float(s.split("=")[1]) for s in a.source_weight}
    tr_src = [source_of(n) for n in meta["train_names"]]
    va_src = [source_of(n) for n in meta["val_names"]]
    tr_cat, va_cat = meta["train_categories"], meta["val_categories"]
    keep_g = np.array([(a.fold < 0 or fold_of(c, a.folds) != a.fold) for c in tr_cat])

    # Training pairs as flat tensors with their graph ids.
    def flat(D, keep, blur=False):
        gi = np.nonzero(keep)[0]
        offs, ns = D["graph"][gi, 0], D["graph"][gi, 1]
        idx = np.concatenate([np.arange(o, o + n) for o, n in zip(offs, ns)])
        gid = np.repeat(np.arange(len(gi)), ns)
        xt = rows(D["xt_blur" if blur else "xt"][gi], True)
        return dict(gi=gi, idx=idx, gid=gid, G=len(gi), xt=torch.tensor(xt),
                    xtb=torch.tensor(rows(D["xt_blur"][gi], True)),
                    nid=torch.tensor(D["node"][idx].astype(np.int64)), a=torch.tensor(D["attr"][idx]),
                    p=torch.tensor(columns(D["pair"][idx])), pb=torch.tensor(columns(D["pair_blur"][idx])),
                    y=torch.tensor(D["label"][idx]))

    node_rows = torch.tensor(rows(nodes, False))
    T = flat(tr, keep_g)
    w_g = torch.tensor([weights.get(tr_src[g], 1.0) * tr["weight"][g] for g in T["gi"]], dtype=torch.float32)
    model = Pairwise(F, T["a"].shape[1], T["p"].shape[1])
    opt = torch.optim.AdamW(model.parameters(), lr=a.lr, weight_decay=0.01)
    pos = float((T["y"] < 0.5).sum() / max(1.0, float((T["y"] > 0.5).sum())))
    pos_w = min(10.0, max(1.0, math.sqrt(pos)))
    # graph -> its pair range in T
    starts = np.concatenate([[0], np.cumsum(np.bincount(T["gid"], minlength=T["G"]))])
    steps = a.epochs * math.ceil(T["G"] / a.batch)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=a.lr, total_steps=steps, pct_start=0.1)
    for epoch in range(a.epochs):
        model.train()
        perm = np.random.permutation(T["G"])
        for b0 in range(0, T["G"], a.batch):
            gs = perm[b0:b0 + a.batch]
            sel = np.concatenate([np.arange(starts[g], starts[g + 1]) for g in gs])
            local = np.repeat(np.arange(len(gs)), [starts[g + 1] - starts[g] for g in gs])
            blur = torch.tensor(np.random.rand(len(gs)) < a.category_dropout)
            pblur = torch.tensor(np.random.rand(len(gs)) < a.prior_dropout)
            gid = torch.tensor(local)
            bl = pblur[gid]
            xt = torch.where(blur[:, None], T["xtb"][gs], T["xt"][gs])
            p = torch.where(bl[:, None], T["pb"][sel], T["p"][sel])
            z = model(xt, gid, node_rows, T["nid"][sel], T["a"][sel], p, a.dropout)
            y = T["y"][sel]
            lsm = segment_logsoftmax(z, gid, len(gs))
            ysum = torch.zeros(len(gs)).index_add_(0, gid, y)
            lw = -(y / ysum.clamp(min=1e-9)[gid] * lsm)
            listwise = torch.zeros(len(gs)).index_add_(0, gid, lw)
            bce = torch.nn.functional.binary_cross_entropy_with_logits(
                z, y, pos_weight=torch.tensor(pos_w), reduction="none")
            cnt = torch.zeros(len(gs)).index_add_(0, gid, torch.ones_like(y))
            bceg = torch.zeros(len(gs)).index_add_(0, gid, bce) / cnt
            wg = w_g[gs]
            loss = ((listwise + 0.3 * bceg) * wg).sum() / wg.sum()
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
    # Validation
    model.eval()
    val_objects = set()
    if a.votes:
        val_objects = {o for o in json.load(open(a.votes))["splits"]["val"]}
    V = flat(va, np.ones(len(va_src), dtype=bool))
    heldout_g = np.array([a.fold >= 0 and fold_of(c, a.folds) == a.fold for c in va_cat])
    with torch.no_grad():
        ho = torch.tensor(heldout_g)[torch.tensor(V["gid"])]
        p = torch.where(ho[:, None], V["pb"], V["p"])
        z = model(V["xt"], torch.tensor(V["gid"]), node_rows, V["nid"], V["a"], p).numpy()
    y = V["y"].numpy()
    starts = np.concatenate([[0], np.cumsum(np.bincount(V["gid"], minlength=V["G"]))])
    groups = {}
    for g in range(V["G"]):
        r = ranking(z, y, starts[g], starts[g + 1] - starts[g])
        if r is None:
            continue
        src = va_src[g]
        keys = [src]
        raw = meta["val_names"][g].rsplit("/", 1)[-1].rsplit("_", 1)[0]  # "sanitary_pads_1" -> sanitary_pads
        if src == "housekeep" and raw in val_objects:
            keys.append("housekeep-valobj")
        if a.fold >= 0 and src in ("procthor", "ithor"):
            keys.append(src + ("-heldout" if heldout_g[g] else "-seen"))
        for k in keys:
            groups.setdefault(k, []).append(r)
    out = {}
    for k in sorted(groups):
        m = np.array(groups[k]).mean(0)
        out[k] = dict(n=len(groups[k]), top1=round(float(m[0]), 4), top3=round(float(m[1]), 4), ap=round(float(m[2]), 4))
    print(json.dumps({"args": {k: v for k, v in vars(a).items() if k not in ("dump", "votes")}, "val": out}))


if __name__ == "__main__":
    sys.exit(main())
