"""Figures of the main job (doc/model.md, section 6), matplotlib's Figure API, PNG files.

Every figure has one column per case (a Table 1 run or another flume case) and draws the
single and multi stages of that case side by side (same axes, two lines). Inputs are the
`RunStatistics` objects of bedload.report.
"""

from matplotlib.figure import Figure
import numpy as np

from .layout import MODES

STYLE = {"single": dict(color="tab:blue", lw=1.4), "multi": dict(color="tab:red", lw=1.4)}


# margins of every grid (inches): room for tick labels, axis labels and the column titles;
# fixed, because matplotlib's constrained layout took 40% of the report's drawing time
MARGINS = dict(left=0.62, right=0.12, bottom=0.48, top=0.32)
GAPS = dict(wspace=0.36, hspace=0.52)    # between panels, in units of the mean panel size


def _grid(nrows, ncols, width=3.0, height=2.4):
    fig_width, fig_height = width * ncols, height * nrows
    fig = Figure(figsize=(fig_width, fig_height))
    axes = fig.subplots(nrows, ncols, squeeze=False, gridspec_kw=dict(
        left=MARGINS["left"] / fig_width, right=1 - MARGINS["right"] / fig_width,
        bottom=MARGINS["bottom"] / fig_height, top=1 - MARGINS["top"] / fig_height, **GAPS))
    return fig, axes


def _label_runs(axes, runs):
    for col, (run, st) in enumerate(runs):
        axes[0, col].set_title(f"{st.case.label}, tau* = {st.case.taustar:.2f}")


def pdf_grid(runs, quantities, path, scale=None, xlabel=None):
    """One row per quantity of the wall histograms, one column per run."""
    scale = scale or {}
    xlabel = xlabel or {}
    fig, axes = _grid(len(quantities), len(runs))
    for col, (run, st) in enumerate(runs):
        for row, q in enumerate(quantities):
            ax = axes[row, col]
            for mode in MODES:
                if mode not in st.modes:
                    continue
                pdf = st.modes[mode].wall_online[q]
                s = scale.get(q, 1.0) if not callable(scale.get(q)) else scale[q](st)
                ax.plot(pdf.centres / s, pdf.density * s, label=mode, **STYLE[mode])
            ax.set_xlabel(xlabel.get(q, q))
            if col == 0:
                ax.set_ylabel("probability density")
    _label_runs(axes, runs)
    axes[0, 0].legend(fontsize=8)
    fig.savefig(path, dpi=90)
    return path


def height_profiles(runs, path):
    """p(y/d) and u_p(y/d) (with the log law) per run."""
    fig, axes = _grid(2, len(runs), height=2.8)
    for col, (run, st) in enumerate(runs):
        d = st.case.d
        top = 0.0
        for mode in MODES:
            if mode not in st.modes:
                continue
            prof = st.modes[mode].profile
            y = prof.centres / d
            # u_p only where there are grains to average (> 0.05% of the samples per bin)
            seen = prof.pdf * np.gradient(prof.centres) > 5e-4
            top = max(top, y[seen].max() if seen.any() else 0)
            axes[0, col].plot(prof.pdf * d, y, label=mode, **STYLE[mode])
            axes[1, col].plot(prof.u[seen], y[seen], label=mode, **STYLE[mode])
        yy = np.linspace(0.05, max(top, 1.0), 100)
        axes[1, col].plot(st.case.flow_velocity(yy * d), yy, "k--", lw=0.8, label="log law U(y)")
        axes[0, col].set_xlabel("p(y/d)")
        axes[1, col].set_xlabel("u_p (cm/s)")
        for row in (0, 1):
            axes[row, col].set_ylim(0, max(top, 1.0))
            axes[row, 0].set_ylabel("y/d")
    _label_runs(axes, runs)
    axes[0, 0].legend(fontsize=8)
    axes[1, 0].legend(fontsize=8)
    fig.savefig(path, dpi=90)
    return path


def collision_heights(runs, path):
    fig, axes = _grid(1, len(runs))
    for col, (run, st) in enumerate(runs):
        ax = axes[0, col]
        multi = st.modes.get("multi")
        if multi and multi.collision_online is not None:
            pdf = multi.collision_online
            d = st.case.d
            ax.plot(pdf.density * d, pdf.centres / d, **STYLE["multi"], label="multi")
            ax.set_ylim(0, pdf.centres[pdf.density > 0].max() / d if (pdf.density > 0).any()
                        else 1)
        ax.set_xlabel("PDF of collision height")
        if col == 0:
            ax.set_ylabel("y/d")
    _label_runs(axes, runs)
    fig.savefig(path, dpi=90)
    return path


def trajectories(runs, path, count=4):
    fig, axes = _grid(2, len(runs), width=3.4)
    for col, (run, st) in enumerate(runs):
        d = st.case.d
        for row, mode in enumerate(MODES):
            ax = axes[row, col]
            data = st.modes.get(mode)
            if data is None or not data.trace:
                continue
            for atom in sorted(data.trace)[:count]:
                tr = data.trace[atom]
                ax.plot((tr[:, 1] - tr[0, 1]) / d, tr[:, 2] / d, lw=0.8, label=f"grain {atom}")
            ax.set_xlabel("x/d (from start)")
            ax.set_ylabel(f"{mode}: y/d")
    _label_runs(axes, runs)
    fig.savefig(path, dpi=90)
    return path


def collision_timeseries(runs, path, window=30):
    """u and v of the two grains of one grain-grain collision, around it."""
    fig, axes = _grid(2, len(runs))
    for col, (run, st) in enumerate(runs):
        multi = st.modes.get("multi")
        found = multi.collision_pair if multi else None
        if not found:
            axes[0, col].text(0.5, 0.5, "no collision\nbetween traced grains", ha="center",
                              transform=axes[0, col].transAxes)
            continue
        a, b, step, dt = found["a"], found["b"], found["step"], found["dt"]
        for atom, colour in ((a, "tab:purple"), (b, "tab:green")):
            tr = multi.trace[atom]
            near = np.abs(tr[:, 0] - step) <= window
            t = (tr[near, 0] - step) * dt * 1e3
            axes[0, col].plot(t, tr[near, 3], color=colour, lw=1.2, label=f"grain {atom}")
            axes[1, col].plot(t, tr[near, 4], color=colour, lw=1.2, label=f"grain {atom}")
        for row, name in ((0, "u (cm/s)"), (1, "v (cm/s)")):
            axes[row, col].axvline(0, color="k", lw=0.6, ls=":")
            axes[row, col].set_ylabel(name)
            axes[row, col].set_xlabel("time from collision (ms)")
        axes[0, col].legend(fontsize=8)
    _label_runs(axes, runs)
    fig.savefig(path, dpi=90)
    return path


def mean_bed_velocities(runs, path):
    """Mean (u, v) just before and just after bed contacts against tau*."""
    fig, axes = _grid(1, 2, width=4.0, height=3.0)
    names = (("u_in", "u before"), ("u_out", "u after"), ("v_in", "v before"),
             ("v_out", "v after"))
    for mode in MODES:
        tau = [st.case.taustar for _, st in runs if mode in st.modes]
        for k, (key, label) in enumerate(names):
            ax = axes[0, 0 if key.startswith("u") else 1]
            values = [st.modes[mode].summary[key] for _, st in runs if mode in st.modes]
            ax.plot(tau, values, marker="os"[k % 2], ls="-" if mode == "single" else "--",
                    color=STYLE[mode]["color"], label=f"{mode}: {label}")
    for ax, name in zip(axes[0], ("mean u at bed contacts (cm/s)", "mean v at bed contacts (cm/s)")):
        ax.set_xlabel("tau* (the case's taustar; Table 1: its label)")
        ax.set_ylabel(name)
        ax.legend(fontsize=7)
    fig.savefig(path, dpi=90)
    return path


def convergence(runs, path, tolerance):
    fig, axes = _grid(1, len(runs))
    for col, (run, st) in enumerate(runs):
        ax = axes[0, col]
        for mode in MODES:
            data = st.modes.get(mode)
            if data is None or data.converge.size == 0:
                continue
            ax.semilogy(data.converge[:, 1], data.converge[:, 2], marker="o", ms=3,
                        label=f"{mode} p(y)", **STYLE[mode])
            ax.semilogy(data.converge[:, 1], np.maximum(data.converge[:, 3], 1e-6), ls="--",
                        label=f"{mode} u_p(y)", color=STYLE[mode]["color"])
        ax.axhline(tolerance, color="k", lw=0.7, ls=":")
        ax.set_xlabel("block")
        if col == 0:
            ax.set_ylabel("change between blocks")
    _label_runs(axes, runs)
    axes[0, 0].legend(fontsize=7)
    fig.savefig(path, dpi=90)
    return path
