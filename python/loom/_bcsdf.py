"""The fiber models as objects, evaluated over numpy arrays.

Directions are unit vectors in the fiber's frame (docs/conventions.md: x along the fiber,
pointing away from it), h in [-1, 1] the offset across it. Inputs broadcast against each
other as numpy arrays do: h of shape S, directions of shape S + (3,)."""

import json

import numpy as np

from . import _loom
from ._convert import plain as _plain


def _triple(x):
    return [float(v) for v in np.broadcast_to(np.asarray(x, dtype=float), (3,))]


class _Model(_loom.Bcsdf):
    """What both models share: eval, pdf, sample and their parameters."""

    @classmethod
    def from_document(cls, doc):
        """The model of a loom.thread/1 document held as a dict (loom.fit's "thread",
        loom.invert's result, `params`), validated as the file reader validates it."""
        model = cls.__new__(cls)
        _loom.Bcsdf.__init__(model, json.dumps(_plain(doc)))
        expected = "chiang" if issubclass(cls, ChiangBcsdf) else "thread"
        if cls is not _Model and model.model != expected:
            raise _loom.Error(f"the document holds a fiber of model '{model.model}', not "
                              f"'{expected}' (parameters)")
        return model

    @property
    def params(self):
        """The loom.thread/1 document of the parameters (as such a file holds them)."""
        return json.loads(self._document())

    def save(self, path):
        """Writes the parameters as a loom.thread/1 file (loom render's `thread` bsdf and
        loom.read_fiber read it)."""
        with open(path, "w", encoding="utf-8") as f:
            json.dump(self.params, f, indent=2)
            f.write("\n")

    def eval(self, h, wo, wi):
        """The projected BCSDF (cosine included) at (h, wo, wi): shape S + (3,), RGB."""
        h, wo, wi, shape = _broadcast(h, wo, wi)
        return self._eval(h, wo, wi).reshape(shape + (3,))

    def pdf(self, h, wo, wi):
        """The solid-angle density with which sample() draws wi at (h, wo): shape S."""
        h, wo, wi, shape = _broadcast(h, wo, wi)
        return self._pdf(h, wo, wi).reshape(shape)

    def sample(self, h, wo, uc, u):
        """Directions drawn at (h, wo) from uniform numbers uc (shape S) and u (S + (2,))
        in [0, 1). Returns a dict of arrays: wi (S + (3,)), value (the BCSDF there, S +
        (3,)), pdf (S), weight (value / pdf, S + (3,)), lobe (S: 0 R, 1 TT, 2 TRT,
        3 the residual) and valid (S); an invalid sample carries no energy."""
        h = np.asarray(h, dtype=float)
        wo = np.asarray(wo, dtype=float)
        uc = np.asarray(uc, dtype=float)
        u = np.asarray(u, dtype=float)
        shape = np.broadcast_shapes(h.shape, wo.shape[:-1], uc.shape, u.shape[:-1])
        flat = int(np.prod(shape, dtype=np.int64))
        h = np.broadcast_to(h, shape).reshape(flat)
        wo = np.broadcast_to(wo, shape + (3,)).reshape(flat, 3)
        uc = np.broadcast_to(uc, shape).reshape(flat)
        u = np.broadcast_to(u, shape + (2,)).reshape(flat, 2)
        wi, value, pdf, lobe = self._sample(h, wo, uc, u)
        valid = pdf > 0
        weight = np.zeros_like(value)
        weight[valid] = value[valid] / pdf[valid, None]
        return {"wi": wi.reshape(shape + (3,)), "value": value.reshape(shape + (3,)),
                "pdf": pdf.reshape(shape), "weight": weight.reshape(shape + (3,)),
                "lobe": lobe.reshape(shape), "valid": valid.reshape(shape)}

    def __repr__(self):
        p = {k: v for k, v in self.params.items() if k not in ("schema", "model", "source")}
        return f"loom.{type(self).__name__}({p})"


def _broadcast(h, wo, wi):
    h = np.asarray(h, dtype=float)
    wo = np.asarray(wo, dtype=float)
    wi = np.asarray(wi, dtype=float)
    for name, w in (("wo", wo), ("wi", wi)):
        if w.ndim == 0 or w.shape[-1] != 3:
            raise _loom.Error(f"{name} must end in an axis of 3 (x, y, z), got shape "
                              f"{w.shape} (BCSDF)")
    shape = np.broadcast_shapes(h.shape, wo.shape[:-1], wi.shape[:-1])
    flat = int(np.prod(shape, dtype=np.int64))
    return (np.broadcast_to(h, shape).reshape(flat),
            np.broadcast_to(wo, shape + (3,)).reshape(flat, 3),
            np.broadcast_to(wi, shape + (3,)).reshape(flat, 3), shape)


class ChiangBcsdf(_Model):
    """One fiber after Chiang et al. 2016 (the single-fiber model the thread BCSDF is
    built on): index eta, absorption sigma_a per unit fiber radius (one value or RGB),
    longitudinal and azimuthal roughness beta_m, beta_n in [0.01, 1], cuticle tilt in
    degrees. Defaults as Loom's."""

    def __init__(self, eta=1.55, sigma_a=0.0, beta_m=0.3, beta_n=0.3, tilt_deg=2.0):
        super().__init__(json.dumps({
            "model": "chiang", "eta": float(eta), "sigma_a": _triple(sigma_a),
            "beta_m": float(beta_m), "beta_n": float(beta_n), "tilt_deg": float(tilt_deg)}))


class ThreadBcsdf(_Model):
    """The thread BCSDF of Xia et al. (supplement eq. 4): three lobes R, TT, TRT with
    longitudinal roughness alpha and azimuthal roughness beta (one value or three, each
    in [0.01, 1]), scale factors `scale` (three constants lambda_0..2, or the eq. 5
    object {"form": "eq5", "r0a": ...} as a loom.thread/1 file holds it), absorption
    sigma_a per unit thread radius (one value or RGB), fiber index eta and cuticle tilt
    in degrees. Defaults as Loom's. ThreadBcsdf.from_file reads a loom.thread/1 file."""

    def __init__(self, eta=1.55, sigma_a=0.0, alpha=0.3, beta=0.3, tilt_deg=0.0,
                 scale=(0.2, 0.6, 0.2)):
        if isinstance(scale, dict):
            scale = dict(scale)
        else:
            scale = {"form": "constant", "lambda": _triple(scale)}
        super().__init__(json.dumps({
            "model": "thread", "eta": float(eta), "sigma_a": _triple(sigma_a),
            "alpha": _triple(alpha), "beta": _triple(beta), "tilt_deg": float(tilt_deg),
            "scale": scale}))

    @classmethod
    def from_file(cls, path):
        """The thread of a loom.thread/1 file (loom fit's --thread-out, loom invert)."""
        model = read_fiber(path)
        if not isinstance(model, cls):
            raise _loom.Error(f"holds a fiber of model '{model.model}', not a thread BCSDF "
                              f"({path})")
        return model


def read_fiber(path):
    """The fiber model of a loom.thread/1 file: a ThreadBcsdf or a ChiangBcsdf."""
    doc = json.loads(_loom.read_fiber_document(str(path)))
    return (ChiangBcsdf if doc["model"] == "chiang" else ThreadBcsdf).from_document(doc)
