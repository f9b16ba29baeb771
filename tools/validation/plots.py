"""Figures of the validation report (PNG, matplotlib Agg); strains in percent, SPEC 8 signs."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


class Figures:
    """Collects the PNGs of one report; `rel` is the path the markdown links to."""

    def __init__(self, img_dir, md_dir):
        self.img_dir, self.md_dir = img_dir, md_dir
        os.makedirs(img_dir, exist_ok=True)
        for f in os.listdir(img_dir):   # the folder is the report's own: no stale figures
            if f.endswith(".png"):
                os.remove(os.path.join(img_dir, f))

    def _save(self, fig, name):
        path = os.path.join(self.img_dir, name)
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        return os.path.relpath(path, self.md_dir)

    def _axes(self, title, xlabel, ylabel, logx=False, logy=False):
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if logx:
            ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        return fig, ax

    def curves(self, name, title, runs, xcol, ycol, xlabel, ylabel, label=None, fx=None, fy=None):
        """One line per run from two history columns (fx, fy transform them); None when empty."""
        fig, ax = self._axes(title, xlabel, ylabel)
        drawn = 0
        for r in runs:
            x, y = r.hist(xcol), r.hist(ycol)
            if x is None or y is None or len(x) < 2:
                continue
            ax.plot(fx(x, r) if fx else x, fy(y, r) if fy else y, lw=1.2,
                    label=label(r) if label else r.name)
            drawn += 1
        if not drawn:
            plt.close(fig)
            return None
        ax.legend(fontsize=7)
        return self._save(fig, name)

    def series(self, name, title, series, xlabel, ylabel, logx=False, logy=False, diagonal=False,
               hline=None, scatter=False):
        """series: {label: (x, y[, yerr])}, one marked line each (markers only with scatter);
        NaN points are left out."""
        fig, ax = self._axes(title, xlabel, ylabel, logx, logy)
        drawn = 0
        for lab, xy in series.items():
            x, y = np.asarray(xy[0], float), np.asarray(xy[1], float)
            keep = np.isfinite(x) & np.isfinite(y)
            if logx:
                keep &= x > 0
            if logy:
                keep &= y > 0
            if not keep.any():
                continue
            if len(xy) > 2 and xy[2] is not None:
                e = np.nan_to_num(np.asarray(xy[2], float))
                ax.errorbar(x[keep], y[keep], yerr=e[keep], marker="o", capsize=3, label=lab)
            else:
                ax.plot(x[keep], y[keep], "o" if scatter else "o-", label=lab)
            drawn += 1
        if not drawn:
            plt.close(fig)
            return None
        if diagonal:
            lo, hi = ax.get_xlim()
            ax.plot([lo, hi], [lo, hi], "k--", lw=0.8, label="y = x")
        if hline is not None:
            ax.axhline(hline, color="k", lw=0.6)
        ax.legend(fontsize=7)
        return self._save(fig, name)


def pct(v, r=None):
    return 100 * np.asarray(v)


def pct_abs(v, r=None):
    return 100 * np.abs(np.asarray(v))


def rel_time(t, r=None):
    return np.asarray(t) - t[0]
