"""Plain-PyTorch reference of the CSG-TL model, written from PyTorch Geometric's semantics
(GATConv, TransformerConv with edge_dim; method.md section 3), not from libcsg's C++.

Reads libcsg's "csg-model" weights files (docs/model-format.md) and GraphInput JSON dumps.
"""
import json
import math
import struct
import warnings

import numpy as np
import torch

warnings.filterwarnings("ignore", message="scatter_reduce")

MAGIC = b"csg-model\n\x1a\x00"


def load_weights(path, dtype=torch.float32):
    """Header and named tensors of a csg-model file (format versions 1 and 2; docs/model-format.md)."""
    with open(path, "rb") as f:
        raw = f.read()
    if raw[:12] != MAGIC:
        raise ValueError(f"{path}: not a csg-model file")
    version, hlen = struct.unpack_from("<IQ", raw, 12)
    if version not in (1, 2):
        raise ValueError(f"{path}: version {version}")
    body = raw if version == 1 else raw[:-48]  # version 2 ends with a 48-byte trailer
    header = json.loads(body[24:24 + hlen].decode("utf-8"))
    data_at = (24 + hlen + 63) // 64 * 64
    data = body[data_at:]
    tensors = {}
    for t in header["tensors"]:
        rows, cols = t["shape"]
        arr = np.frombuffer(data, dtype="<f4", count=rows * cols, offset=t["offset"]).reshape(rows, cols)
        tensors[t["name"]] = torch.tensor(arr.astype(np.float64), dtype=dtype)
    return header, tensors


def graph_from_json(j, dtype=torch.float32):
    """The model's message-passing inputs: node features (target last) and the scene edges."""
    x = torch.tensor(j["node_features"], dtype=dtype).reshape(len(j["node_features"]), -1)
    xt = torch.tensor(j["target_features"], dtype=dtype).reshape(1, -1)
    if x.shape[0] == 0:
        x = x.reshape(0, xt.shape[1])
    table = torch.tensor(j["edge_table"], dtype=dtype)
    numeric = torch.tensor(j["edge_numeric"], dtype=dtype) if len(j["edge_numeric"]) else None
    attrs = torch.tensor(j["node_attributes"], dtype=dtype) if j.get("node_attributes") else None
    priors = torch.tensor(j["pair_priors"], dtype=dtype) if j.get("pair_priors") else None
    return dict(x=x, xt=xt, src=torch.tensor(j["edge_src"], dtype=torch.long),
                dst=torch.tensor(j["edge_dst"], dtype=torch.long), table=table,
                efeat=torch.tensor(j["edge_feature"], dtype=torch.long),
                tfeat=torch.tensor(j["target_edge_feature"], dtype=torch.long), numeric=numeric,
                attrs=attrs, priors=priors, scored=j.get("scored", x.shape[0]))


def group_softmax(e, index, n):
    """torch_geometric.utils.softmax: exp(e - max) / (sum + 1e-16) over entries sharing index."""
    idx = index.unsqueeze(-1).expand_as(e)
    mx = torch.full((n, e.shape[1]), -math.inf, dtype=e.dtype).scatter_reduce(0, idx, e.detach(), "amax", include_self=True)
    ex = (e - mx[index]).exp()
    s = torch.zeros((n, e.shape[1]), dtype=e.dtype).index_add(0, index, ex) + 1e-16
    return ex / s[index]


def gat_conv(x, src, dst, W, att_src, att_dst, bias):
    n = x.shape[0]
    H, C = att_src.shape
    keep = src != dst  # remove_self_loops, then add_self_loops
    loop = torch.arange(n)
    src = torch.cat([src[keep], loop])
    dst = torch.cat([dst[keep], loop])
    h = (x @ W.t()).view(n, H, C)
    a_s = (h * att_src.view(1, H, C)).sum(-1)
    a_d = (h * att_dst.view(1, H, C)).sum(-1)
    e = torch.nn.functional.leaky_relu(a_s[src] + a_d[dst], 0.2)
    alpha = group_softmax(e, dst, n)
    out = torch.zeros((n, H, C), dtype=x.dtype).index_add(0, dst, h[src] * alpha.unsqueeze(-1))
    return out.reshape(n, H * C) + bias.view(1, -1)


def transformer_conv(x, src, dst, edge_attr, T, H, C, beta):
    n = x.shape[0]
    q = (x @ T["tc.lin_query.weight"].t() + T["tc.lin_query.bias"]).view(n, H, C)
    k = (x @ T["tc.lin_key.weight"].t() + T["tc.lin_key.bias"]).view(n, H, C)
    v = (x @ T["tc.lin_value.weight"].t() + T["tc.lin_value.bias"]).view(n, H, C)
    e = (edge_attr @ T["tc.lin_edge.weight"].t()).view(-1, H, C)
    key_j = k[src] + e
    alpha = (q[dst] * key_j).sum(-1) / math.sqrt(C)
    alpha = group_softmax(alpha, dst, n)
    msg = (v[src] + e) * alpha.unsqueeze(-1)
    out = torch.zeros((n, H, C), dtype=x.dtype).index_add(0, dst, msg).view(n, H * C)
    x_r = x @ T["tc.lin_skip.weight"].t() + T["tc.lin_skip.bias"]
    if beta:
        b = torch.sigmoid(torch.cat([out, x_r, out - x_r], dim=-1) @ T["tc.lin_beta.weight"].t())
        return b * x_r + (1 - b) * out
    return out + x_r


def prior_use(a):
    """The set of places the pair priors enter (architecture.prior_use, e.g. "target_edge+head")."""
    use = a.get("prior_use", "none")
    return set() if use == "none" else set(use.split("+"))


def forward(header, T, g):
    """Logits of every scene node (Eq. 2 before the sigmoid and the calibration)."""
    a = header["architecture"]
    N = g["x"].shape[0]
    dt = g["x"].dtype
    A = a.get("node_attributes", 0)
    P = a.get("pair_priors", 0)
    use = prior_use(a) if P else set()
    # node rows: [x, attributes, priors if node_input]; the target row: [x_t, 0, 0]
    rows, trow = [g["x"]], [g["xt"]]
    if A:
        rows.append(g["attrs"].reshape(N, A)); trow.append(torch.zeros((1, A), dtype=dt))
    x_fused = torch.cat([torch.cat(rows, 1), torch.cat(trow, 1)], 0)  # what v_hat keeps
    if "node_input" in use:
        rows.append(g["priors"].reshape(N, P)); trow.append(torch.zeros((1, P), dtype=dt))
    x0 = torch.cat([torch.cat(rows, 1), torch.cat(trow, 1)], 0)
    G = a["edge_numeric_features"]
    Pe = P if "target_edge" in use else 0
    # scene edges [table row, numeric, 0]; target links [table row, 0, priors if target_edge]
    e_scene = g["table"][g["efeat"]].reshape(-1, g["table"].shape[1])
    E = e_scene.shape[0]
    parts = [e_scene]
    if G > 0:
        num = g["numeric"] if g["numeric"] is not None else torch.zeros((0, G), dtype=dt)
        parts.append(num.reshape(-1, G))
    if Pe:
        parts.append(torch.zeros((E, Pe), dtype=dt))
    e_scene = torch.cat(parts, 1)
    parts = [g["table"][g["tfeat"]]]
    if G > 0:
        parts.append(torch.zeros((N, G), dtype=dt))
    if Pe:
        parts.append(g["priors"].reshape(N, P))
    e_t = torch.cat(parts, 1)
    nodes = torch.arange(N)
    tgt = torch.full((N,), N, dtype=torch.long)
    src = [g["src"], nodes]
    dst = [g["dst"], tgt]
    attrs = [e_scene, e_t]
    if a["target_flow"] == "both_ways":
        src.append(tgt)
        dst.append(nodes)
        attrs.append(e_t)
    src, dst, attrs = torch.cat(src), torch.cat(dst), torch.cat(attrs, 0)
    elu = torch.nn.functional.elu
    h = x0
    for layer in range(1, a["gat"]["layers"] + 1):
        p = f"gat{layer}."
        h = elu(gat_conv(h, src, dst, T[p + "lin.weight"], T[p + "att_src"], T[p + "att_dst"], T[p + "bias"]))
    tr = a["transformer"]
    h = transformer_conv(h, src, dst, attrs, T, tr["heads"], tr["channels"], tr["beta"])
    vhat = torch.cat([h, x_fused], 1)
    pair = [vhat[N:N + 1].expand(N, -1), vhat[:N]]
    if "head" in use:
        pair.append(g["priors"].reshape(N, P))
    hid = torch.relu(torch.cat(pair, 1) @ T["head.lin1.weight"].t() + T["head.lin1.bias"])
    z = (hid @ T["head.lin2.weight"].t() + T["head.lin2.bias"]).view(-1)
    R = a["head"].get("bilinear_rank", 0)
    if R:
        bt = vhat[N:N + 1] @ T["head.bilinear_target.weight"].t()
        bi = vhat[:N] @ T["head.bilinear_item.weight"].t()
        z = z + (bi * bt).sum(-1) / math.sqrt(R)
    if "logit" in use:
        z = z + (g["priors"].reshape(N, P) @ T["head.prior.weight"].t()).view(-1)
    return z


def probabilities(header, logits, scored=None):
    """The calibrated likelihoods sigmoid(scale * z + bias + log_items * ln N), N the number of
    scored items (`scored`: the stationary items, before any known movable node; default every
    node; identity calibration in version 1)."""
    c = header.get("calibration", {"scale": 1.0, "bias": 0.0})
    n = logits.shape[-1] if scored is None else scored
    return torch.sigmoid(c["scale"] * logits + c["bias"] + c.get("log_items", 0.0) * math.log(max(n, 1)))


def bce_loss(logits, labels, pos_weight=1.0):
    """Paper Eq. 4: mean over the graph's nodes of the (optionally positive-weighted) BCE."""
    return torch.nn.functional.binary_cross_entropy_with_logits(
        logits, labels, pos_weight=torch.tensor(pos_weight, dtype=logits.dtype), reduction="mean")


def training_loss(logits, labels, pos_weight=1.0, bce_weight=1.0, listwise_weight=0.0):
    """bce_weight * Eq. 4 + listwise_weight * cross-entropy of softmax(logits) against labels / sum(labels)."""
    loss = bce_weight * bce_loss(logits, labels, pos_weight)
    if listwise_weight > 0 and float(labels.sum()) > 0:
        loss = loss - listwise_weight * (labels / labels.sum() * torch.log_softmax(logits, 0)).sum()
    return loss
