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
    with open(path, "rb") as f:
        raw = f.read()
    if raw[:12] != MAGIC:
        raise ValueError(f"{path}: not a csg-model file")
    version, hlen = struct.unpack_from("<IQ", raw, 12)
    if version != 1:
        raise ValueError(f"{path}: version {version}")
    header = json.loads(raw[24:24 + hlen].decode("utf-8"))
    data_at = (24 + hlen + 63) // 64 * 64
    data = raw[data_at:]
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
    return dict(x=x, xt=xt, src=torch.tensor(j["edge_src"], dtype=torch.long),
                dst=torch.tensor(j["edge_dst"], dtype=torch.long), table=table,
                efeat=torch.tensor(j["edge_feature"], dtype=torch.long),
                tfeat=torch.tensor(j["target_edge_feature"], dtype=torch.long), numeric=numeric)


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


def forward(header, T, g):
    """Logits of every scene node (Eq. 2 before the sigmoid)."""
    a = header["architecture"]
    N = g["x"].shape[0]
    x0 = torch.cat([g["x"], g["xt"]], 0)
    G = a["edge_numeric_features"]
    # scene edges, then the target links (category-pair features only, zero numeric attributes)
    e_scene = g["table"][g["efeat"]]
    if G > 0:
        num = g["numeric"] if g["numeric"] is not None else torch.zeros((0, G), dtype=x0.dtype)
        e_scene = torch.cat([e_scene.reshape(-1, g["table"].shape[1]), num.reshape(-1, G)], 1)
    e_t = g["table"][g["tfeat"]]
    if G > 0:
        e_t = torch.cat([e_t, torch.zeros((N, G), dtype=x0.dtype)], 1)
    nodes = torch.arange(N)
    tgt = torch.full((N,), N, dtype=torch.long)
    src = [g["src"], nodes]
    dst = [g["dst"], tgt]
    attrs = [e_scene.reshape(-1, e_t.shape[1]), e_t]
    if a["target_flow"] == "both_ways":
        src.append(tgt)
        dst.append(nodes)
        attrs.append(e_t)
    src, dst, attrs = torch.cat(src), torch.cat(dst), torch.cat(attrs, 0)
    elu = torch.nn.functional.elu
    h = elu(gat_conv(x0, src, dst, T["gat1.lin.weight"], T["gat1.att_src"], T["gat1.att_dst"], T["gat1.bias"]))
    h = elu(gat_conv(h, src, dst, T["gat2.lin.weight"], T["gat2.att_src"], T["gat2.att_dst"], T["gat2.bias"]))
    tr = a["transformer"]
    h = transformer_conv(h, src, dst, attrs, T, tr["heads"], tr["channels"], tr["beta"])
    vhat = torch.cat([h, x0], 1)
    pair = torch.cat([vhat[N:N + 1].expand(N, -1), vhat[:N]], 1)
    hid = torch.relu(pair @ T["head.lin1.weight"].t() + T["head.lin1.bias"])
    return (hid @ T["head.lin2.weight"].t() + T["head.lin2.bias"]).view(-1)


def bce_loss(logits, labels, pos_weight=1.0):
    """Paper Eq. 4: mean over the graph's nodes of the (optionally positive-weighted) BCE."""
    return torch.nn.functional.binary_cross_entropy_with_logits(
        logits, labels, pos_weight=torch.tensor(pos_weight, dtype=logits.dtype), reduction="mean")
