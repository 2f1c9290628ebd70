#!/usr/bin/python3
"""How much can the known-object context columns add, in rooms? (docs/results.md, "Known objects")

On the examples of `csg-train --train ithor=ROOMS --known-context --dump DIR --dump-only` (the
iTHOR training rooms x01-x20 and the validation rooms x21-x25, each graph with its own random
known fraction of the other movable objects), a listwise linear scorer over the pair columns and
the map attributes is trained on the training graphs and ranks the validation graphs, with and
without the 3 context columns (the last pair columns, docs/method.md §1.1); the count of known
objects on an item and the iTHOR prior alone are reported beside it. Validation data only.

  build/tools/csg-train --train ithor=../shared/data/ithor/rooms --seed 1 --threads 2 --known-context \\
      --attributes map_rooms --priors --prior-use node_input+target_edge+head+logit --features commonsense \\
      --knowledge-match lists --dump out/dump-known --dump-only
  /usr/bin/python3 scripts/prototype/known_context.py out/dump-known
"""
import json
import sys

import numpy as np
import torch


def load(d, split):
    g = np.load(f"{d}/{split}_graph.npy")
    return g, np.load(f"{d}/{split}_pair.npy"), np.load(f"{d}/{split}_attr.npy"), np.load(f"{d}/{split}_label.npy")


def top_k(graphs, score, y):
    t1, t3 = [], []
    for off, n in graphs:
        s, yy = score[off:off + n], y[off:off + n]
        if yy.sum() == 0:
            continue
        order = np.argsort(-s, kind="stable")
        t1.append(yy[order[0]] > 0.5)
        t3.append(yy[order[:3]].max() > 0.5)
    return float(np.mean(t1)), float(np.mean(t3))


def listwise_linear(cols, train, val, epochs=150, seed=0):
    g, p, a, y = train
    x = torch.tensor(np.concatenate([p[:, cols], a[:, :-1]], 1))  # the node-type column is 0 on items
    yt = torch.tensor(y)
    gv, pv, av, yv = val
    xv = torch.tensor(np.concatenate([pv[:, cols], av[:, :-1]], 1))
    torch.manual_seed(seed)
    m = torch.nn.Linear(x.shape[1], 1)
    opt = torch.optim.Adam(m.parameters(), lr=1e-2, weight_decay=1e-4)
    for _ in range(epochs):
        z = m(x).squeeze(-1)
        loss = 0
        for off, n in g:
            yy = yt[off:off + n]
            if yy.sum() > 0:
                loss = loss - (yy / yy.sum() * torch.log_softmax(z[off:off + n], 0)).sum()
        opt.zero_grad()
        loss.backward()
        opt.step()
    with torch.no_grad():
        return top_k(gv, m(xv).squeeze(-1).numpy(), yv)


def main():
    d = sys.argv[1]
    meta = json.load(open(f"{d}/meta.json"))
    P = meta["pair_priors"]
    train, val = load(d, "train"), load(d, "val")
    gv, pv, av, yv = val
    ctx = list(range(P - 3, P))  # max similarity, same category, ln(1 + count)
    print("prior log-odds alone  top-1 %.3f top-3 %.3f" % top_k(gv, pv[:, 0], yv))
    print("known count alone     top-1 %.3f top-3 %.3f" % top_k(gv, pv[:, ctx[2]] + 1e-3 * pv[:, 0], yv))
    print("linear, no context    top-1 %.3f top-3 %.3f" % listwise_linear(list(range(P - 3)), train, val))
    print("linear, with context  top-1 %.3f top-3 %.3f" % listwise_linear(list(range(P)), train, val))


if __name__ == "__main__":
    main()
