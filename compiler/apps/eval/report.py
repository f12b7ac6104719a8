"""``skillc eval report``: success per program × world × variant, distributions, failures.

The HTML report is one self-contained file: the styles inline, the plots
(matplotlib, Agg) embedded as base64 PNG, no external ``src`` or ``href``, so
it can be mailed, attached to CI runs or opened offline.  ``--markdown``
gives the same tables as Markdown.

Success is the tree's SUCCESS *and* every goal holding; an ``error`` episode
(it could not be run) counts as a failure and is also counted apart.
Intervals are Wilson score intervals at 95 %, which stay sensible at 0/n
and n/n, unlike the normal approximation.
"""

from __future__ import annotations

import base64
import html
import io
import math
import re
import statistics
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from skillc.runtime.executor import DEFAULT_MAX_TICKS

Z95 = 1.959963984540054
TOP_FAILURES = 10


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a success rate (``(0, 1)`` when n is 0)."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    # the interval holds p; rounding could put p a hair outside at 0/n and n/n
    return max(0.0, min(p, centre - half)), min(1.0, max(p, centre + half))


@dataclass(slots=True)
class Group:
    """The episodes of one program in one world under one variant."""

    program: str
    world: str
    variant: str
    records: list[dict[str, Any]] = field(default_factory=list)

    @property
    def n(self) -> int:
        """Episodes."""
        return len(self.records)

    @property
    def successes(self) -> int:
        """Episodes that succeeded (the tree and every goal)."""
        return sum(1 for r in self.records if r.get("success"))

    @property
    def errors(self) -> int:
        """Episodes that could not be run."""
        return sum(1 for r in self.records if r.get("status") == "error")

    @property
    def nodes(self) -> str:
        """The program's node count (several when records of several versions are mixed)."""
        counts = sorted({int(r["nodes"]) for r in self.records if r.get("nodes") is not None})
        return "/".join(map(str, counts)) or "-"

    def values(self, name: str) -> list[float]:
        """A numeric field over the episodes that ran."""
        return [float(r[name]) for r in self.records
                if r.get("status") == "ok" and isinstance(r.get(name), int | float)]

    def failed_seeds(self) -> list[int]:
        """The seeds that did not succeed, in order."""
        return sorted(r["seed"] for r in self.records if not r.get("success"))


def group_records(records: Sequence[dict[str, Any]]) -> list[Group]:
    """Records grouped by (program, world, variant), in the order they first appear."""
    groups: dict[tuple[str, str, str], Group] = {}
    for record in records:
        key = (str(record.get("program")), str(record.get("world")), str(record.get("variant")))
        if key not in groups:
            groups[key] = Group(*key)
        groups[key].records.append(record)
    return list(groups.values())


def normalise(message: str) -> str:
    """A failure message with its numbers blanked, so that failures of one kind group together."""
    return re.sub(r"-?\d+(?:\.\d+)?", "N", message)


def common_failures(records: Sequence[dict[str, Any]], top: int = TOP_FAILURES
                    ) -> list[tuple[str, int, dict[str, Any]]]:
    """The most common failure explanations: (pattern, count, an example record)."""
    counts: Counter[str] = Counter()
    example: dict[str, dict[str, Any]] = {}
    for record in records:
        if record.get("success"):
            continue
        pattern = normalise(str(record.get("failure") or "no explanation recorded"))
        counts[pattern] += 1
        example.setdefault(pattern, record)
    return [(p, c, example[p]) for p, c in counts.most_common(top)]


def _stat(values: list[float], digits: int = 0, scale: float = 1.0) -> str:
    if not values:
        return "-"
    qs = _quantiles(values)
    fmt = f"{{:.{digits}f}}"
    median, lo, hi = (fmt.format(v * scale) for v in qs)
    return median if lo == hi else f"{median} [{lo}–{hi}]"


def _quantiles(values: list[float]) -> tuple[float, float, float]:
    """Median, 10th and 90th percentiles."""
    if len(values) == 1:
        return values[0], values[0], values[0]
    deciles = statistics.quantiles(values, n=10, method="inclusive")
    return statistics.median(values), deciles[0], deciles[-1]


def _seeds(seeds: list[int], limit: int = 12) -> str:
    if not seeds:
        return "-"
    shown = ", ".join(map(str, seeds[:limit]))
    return shown + (f", … ({len(seeds)})" if len(seeds) > limit else "")


HEADER = ("program", "world", "variant", "nodes", "success", "rate", "95 % CI", "errors",
          "ticks (median [p10–p90])", "sim s", "wall ms", "failed seeds")


def summary_rows(groups: Sequence[Group]) -> list[tuple[str, ...]]:
    """One row per group: the columns of :data:`HEADER`."""
    rows: list[tuple[str, ...]] = []
    for g in groups:
        lo, hi = wilson(g.successes, g.n)
        rows.append((
            g.program, g.world, g.variant, g.nodes, f"{g.successes}/{g.n}",
            f"{100 * g.successes / g.n:.0f} %" if g.n else "-",
            f"{100 * lo:.1f}–{100 * hi:.1f} %", str(g.errors),
            _stat(g.values("ticks")), _stat(g.values("sim_time"), 2),
            _stat(g.values("wall_time"), 0, 1000.0), _seeds(g.failed_seeds()),
        ))
    return rows


# --------------------------------------------------------------------------- Markdown


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in rows]
    return lines


def markdown_report(records: Sequence[dict[str, Any]], title: str) -> str:
    """The report's tables as Markdown."""
    groups = group_records(records)
    total = sum(g.successes for g in groups)
    lines = [f"# {title}", "", f"{len(records)} episodes, {total} succeeded.", ""]
    lines += _md_table(HEADER, summary_rows(groups))
    failures = common_failures(records)
    if failures:
        lines += ["", "## Most common failures", ""]
        rows = [(str(c), p, f"{e['program']} / {e['world']} / {e['variant']}, seed {e['seed']}")
                for p, c, e in failures]
        lines += _md_table(("episodes", "failure", "example"), rows)
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- HTML


def _png(figure: Any) -> str:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100, bbox_inches="tight")
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _label(g: Group, groups: Sequence[Group]) -> str:
    parts = [g.program]
    if len({x.world for x in groups}) > 1:
        parts.append(g.world)
    if len({x.variant for x in groups}) > 1:
        parts.append(g.variant)
    return " · ".join(parts)


def plots(groups: Sequence[Group]) -> list[tuple[str, str]]:
    """(caption, base64 PNG) of the success rates and the ticks and wall-time distributions."""
    import matplotlib
    from matplotlib.figure import Figure  # no pyplot: no global state, no GUI backend

    version = tuple(int(p) for p in re.findall(r"\d+", matplotlib.__version__)[:2])
    sideways = {"orientation": "horizontal"} if version >= (3, 10) else {"vert": False}

    labels = [_label(g, groups) for g in groups]
    height = max(2.0, 0.32 * len(groups) + 1.0)
    out = []

    fig = Figure(figsize=(7.5, height))
    ax = fig.subplots()
    rates = [g.successes / g.n if g.n else 0.0 for g in groups]
    intervals = [wilson(g.successes, g.n) for g in groups]
    ys = list(range(len(groups)))[::-1]
    ax.barh(ys, rates, color="#4c8bf5", height=0.6)
    ax.errorbar(rates, ys, xerr=[[r - lo for r, (lo, _) in zip(rates, intervals, strict=True)],
                                 [hi - r for r, (_, hi) in zip(rates, intervals, strict=True)]],
                fmt="none", ecolor="#222222", capsize=3, linewidth=1)
    ax.set_yticks(ys, labels, fontsize=8)
    ax.set_xlim(0, 1.0)
    ax.set_xlabel("success rate (bars: Wilson 95 % interval)")
    ax.grid(axis="x", alpha=0.3)
    out.append(("Success rate per program, world and variant", _png(fig)))

    for name, title, scale, unit in (("ticks", "Ticks per episode", 1.0, "ticks"),
                                     ("wall_time", "Wall time per episode", 1000.0, "ms")):
        data = [[v * scale for v in g.values(name)] or [math.nan] for g in groups]
        fig = Figure(figsize=(7.5, height))
        ax = fig.subplots()
        ax.boxplot(data[::-1], widths=0.6, showfliers=True, flierprops={"markersize": 2},
                   **sideways)
        ax.set_yticks(range(1, len(groups) + 1), labels[::-1], fontsize=8)
        ax.set_xlabel(unit)
        ax.grid(axis="x", alpha=0.3)
        out.append((f"{title} (episodes that ran; box: quartiles, whiskers: 1.5 IQR)", _png(fig)))
    return out


_STYLE = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 24px;
       color: #1b1b1b; max-width: 1200px; }
h1 { font-size: 22px; margin-bottom: 4px; } h2 { font-size: 17px; margin-top: 28px; }
p.meta { color: #555; margin-top: 0; }
table { border-collapse: collapse; font-size: 13px; margin: 8px 0; }
th, td { border: 1px solid #d0d0d0; padding: 4px 8px; text-align: left; vertical-align: top; }
th { background: #f2f4f7; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.bad td.rate { color: #b00020; font-weight: 600; } tr.good td.rate { color: #0a7a2f; }
code { font-size: 12px; background: #f5f5f5; padding: 1px 3px; }
figure { margin: 12px 0; } figcaption { font-size: 13px; color: #444; }
"""

_NUMERIC = {3, 4, 5, 7, 8, 9, 10}


def html_report(records: Sequence[dict[str, Any]], title: str, with_plots: bool = True) -> str:
    """The whole report as one self-contained HTML page."""
    esc = html.escape
    groups = group_records(records)
    total = sum(g.successes for g in groups)
    errors = sum(g.errors for g in groups)
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{esc(title)}</title><style>{_STYLE}</style></head><body>",
        f"<h1>{esc(title)}</h1>",
        f'<p class="meta">{len(records)} episodes in {len(groups)} groups; {total} succeeded'
        f"{f', {errors} could not be run' if errors else ''}. Success: the tree returned "
        "SUCCESS and every goal holds.</p>",
        "<h2>Success per program × world × variant</h2>", "<table><tr>",
        *(f"<th>{esc(h)}</th>" for h in HEADER), "</tr>",
    ]
    for g, row in zip(groups, summary_rows(groups), strict=True):
        css = "good" if g.successes == g.n else "bad"
        cells = []
        for i, cell in enumerate(row):
            cls = "rate num" if i == 5 else ("num" if i in _NUMERIC else "")
            cells.append(f'<td class="{cls}">{esc(cell)}</td>' if cls else f"<td>{esc(cell)}</td>")
        parts.append(f'<tr class="{css}">{"".join(cells)}</tr>')
    parts.append("</table>")
    if with_plots and groups:
        for caption, png in plots(groups):
            parts.append(f'<figure><img alt="{esc(caption)}" src="data:image/png;base64,{png}">'
                         f"<figcaption>{esc(caption)}</figcaption></figure>")
    failures = common_failures(records)
    parts.append("<h2>Most common failures</h2>")
    if not failures:
        parts.append("<p>None: every episode succeeded.</p>")
    else:
        parts.append("<table><tr><th>episodes</th><th>failure (numbers as N)</th>"
                     "<th>example</th><th>reproduce</th></tr>")
        for pattern, count, example in failures:
            where = f"{example['program']} / {example['world']} / {example['variant']}, " \
                    f"seed {example['seed']}"
            text = example.get("failure") or ""
            parts.append(
                f'<tr><td class="num">{count}</td><td>{esc(pattern)}</td>'
                f"<td>{esc(where)}<br><small>{esc(text)}</small></td>"
                f"<td><code>{esc(command(example))}</code></td></tr>")
        parts.append("</table>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def command(record: dict[str, Any]) -> str:
    """The ``skillc run`` command line that reproduces the episode of ``record``."""
    words = ["skillc", "run", str(record.get("file")), "--world", str(record.get("world")),
             "--seed", str(record.get("seed"))]
    for goal in record.get("goals") or ():
        words += ["--goal", str(goal)]
    for key, value in sorted((record.get("options") or {}).items()):
        items = value if isinstance(value, list) else [value]
        text = ",".join("none" if v is None else str(v).lower() if isinstance(v, bool) else str(v)
                        for v in items)
        words += ["--option", f"{key}={text}"]
    if record.get("level"):
        words.append(f"-O{record['level']}")
    if record.get("main"):
        words += ["--main", str(record["main"])]
    if record.get("max_ticks") not in (None, DEFAULT_MAX_TICKS):
        words += ["--max-ticks", str(record["max_ticks"])]
    if record.get("outcomes"):
        words += ["--outcomes", str(record["outcomes"])]
    return " ".join(words)
