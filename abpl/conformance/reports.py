"""Machine-readable reports of a run: JSON, and JUnit XML for CI systems."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path

from abpl.conformance.runner import Outcome


def summary(outcomes: list[Outcome]) -> dict[str, int]:
    counts = Counter(o.status for o in outcomes)
    return {"cases": len(outcomes), **{s: counts.get(s, 0) for s in ("pass", "fail", "skip")}}


def by_area(outcomes: list[Outcome]) -> dict[str, dict[str, int]]:
    areas: dict[str, list[Outcome]] = {}
    for o in outcomes:
        areas.setdefault(o.case.area, []).append(o)
    return {area: summary(items) for area, items in sorted(areas.items())}


def as_json(outcomes: list[Outcome], implementation: str) -> dict:
    return {
        "implementation": implementation,
        "summary": summary(outcomes),
        "areas": by_area(outcomes),
        "cases": [
            {
                "name": o.case.name,
                "area": o.case.area,
                "kind": o.case.kind,
                "description": o.case.description,
                "status": o.status,
                "time_s": round(o.time_s, 4),
                "checks": [
                    {"name": c.name, "status": c.status, "detail": c.detail} for c in o.checks
                ],
            }
            for o in outcomes
        ],
    }


def write_json(outcomes: list[Outcome], implementation: str, path: Path) -> None:
    text = json.dumps(as_json(outcomes, implementation), indent=2)
    path.write_text(text + "\n", encoding="utf-8")


def junit_xml(outcomes: list[Outcome], implementation: str) -> str:
    """One <testsuite> per feature area, one <testcase> per case."""
    root = ET.Element("testsuites", name=f"abpl conformance: {implementation}")
    areas: dict[str, list[Outcome]] = {}
    for o in outcomes:
        areas.setdefault(o.case.area, []).append(o)
    for area, items in sorted(areas.items()):
        counts = summary(items)
        suite = ET.SubElement(
            root,
            "testsuite",
            name=area,
            tests=str(counts["cases"]),
            failures=str(counts["fail"]),
            skipped=str(counts["skip"]),
            errors="0",
            time=f"{sum(o.time_s for o in items):.3f}",
        )
        for o in items:
            case = ET.SubElement(
                suite,
                "testcase",
                classname=area.replace("/", "."),
                name=o.case.name,
                time=f"{o.time_s:.3f}",
            )
            if o.status == "fail":
                failure = ET.SubElement(case, "failure", message=o.problems[0])
                failure.text = "\n".join(o.problems)
            elif o.status == "skip":
                ET.SubElement(case, "skipped", message="; ".join(o.skipped))
            elif o.skipped:
                out = ET.SubElement(case, "system-out")
                out.text = "skipped: " + "; ".join(o.skipped)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


def write_junit(outcomes: list[Outcome], implementation: str, path: Path) -> None:
    path.write_text(junit_xml(outcomes, implementation), encoding="utf-8")
