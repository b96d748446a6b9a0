#!/usr/bin/env python3
"""Build the test FMUs of tests/fmus into OUTDIR/<Name>.fmu.

    python3 tests/fmus/build.py OUTDIR [--force]

Python 3.10+ standard library and gcc only. An FMU is rebuilt only when it is
older than one of its sources (its modelDescription, the C files it is made
of, the headers, this script). On success the script prints one summary line;
on failure it prints the compiler's output and exits with status 1.

Each FMU is descriptions/<Name>.xml (its modelDescription.xml) plus
binaries/x86_64-linux/<modelIdentifier>.so (FMI 2: binaries/linux64/) compiled from src/common.c, the
FMI layer (src/common2.c or src/common3.c) and one model in src/models/. The
model identifier, instantiation token / guid and FMU-state capabilities are
read from the description and passed to the compiler, so they cannot differ.
"""

from __future__ import annotations

import argparse
import os
import random
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
SRC = HERE / "src"
INCLUDE = HERE / "include"
DESCRIPTIONS = HERE / "descriptions"
# Platform folder under binaries/: the FMI 3 platform tuple, the FMI 2 name.
PLATFORM = {3: "x86_64-linux", 2: "linux64"}

# FMU name -> model source in src/models (the FMI version comes from the description)
FMUS = {
    "Dahlquist3": "Dahlquist.c",
    "VanDerPol3": "VanDerPol.c",
    "BouncingBall3": "BouncingBall.c",
    "Feedthrough3": "Feedthrough3.c",
    "Terminator3": "Terminator.c",
    "Stateless3": "Dahlquist.c",
    "Failer3": "Failer.c",
    "Gain3": "Gain.c",
    "MsdMass3": "MsdMass.c",
    "MsdCoupled3": "MsdCoupled.c",
    "Dahlquist2": "Dahlquist.c",
    "VanDerPol2": "VanDerPol.c",
    "Feedthrough2": "Feedthrough2.c",
    "Terminator2": "Terminator.c",
    "Stateless2": "Dahlquist.c",
    "MsdMass2": "MsdMass.c",
    "MsdCoupled2": "MsdCoupled.c",
}

# Broken FMUs for importer error tests (see README.md).
FIXTURES = [
    "corrupt",
    "no_model_description",
    "no_linux_binary",
    "missing_function",
    "model_exchange_only",
]

# -ffp-contract=off: no fused multiply-add, so that MsdMass / MsdCoupled round like
# mimic's Rust units (it is already the default of -std=c11; stated for clarity).
CFLAGS = ["-shared", "-fPIC", "-O2", "-std=c11", "-ffp-contract=off", "-Wall", "-Werror",
          "-fvisibility=hidden"]


class BuildError(Exception):
    pass


def describe(xml_path: Path) -> dict:
    """The facts of a description that the C code must agree with."""
    root = ET.parse(xml_path).getroot()
    version = root.get("fmiVersion")
    interface = root.find("CoSimulation")
    if interface is None:
        interface = root.find("ModelExchange")
    state = "canGetAndSetFMUState" if version.startswith("3") else "canGetAndSetFMUstate"
    serialize = "canSerializeFMUState" if version.startswith("3") else "canSerializeFMUstate"
    return {
        "version": 3 if version.startswith("3") else 2,
        "identifier": interface.get("modelIdentifier"),
        "token": root.get("instantiationToken") or root.get("guid"),
        "state": interface.get(state) == "true",
        "serialize": interface.get(serialize) == "true",
    }


def c_sources(model_source: str, version: int) -> list[Path]:
    return [SRC / "common.c", SRC / f"common{version}.c", SRC / "models" / model_source]


def headers() -> list[Path]:
    return sorted(INCLUDE.glob("*.h")) + sorted(SRC.glob("*.h"))


def compile_library(info: dict, model_source: str, out: Path, extra: list[str] = ()) -> None:
    defines = [
        f'-DMIMIC_MODEL_IDENTIFIER="{info["identifier"]}"',
        f'-DMIMIC_TOKEN="{info["token"]}"',
        f'-DMIMIC_CAN_GET_SET_STATE={int(info["state"])}',
        f'-DMIMIC_CAN_SERIALIZE={int(info["serialize"])}',
    ]
    cmd = ["gcc", *CFLAGS, f"-I{INCLUDE}", *defines, *extra,
           *map(str, c_sources(model_source, info["version"])), "-o", str(out), "-lm"]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True)
    except FileNotFoundError:
        raise BuildError("gcc not found") from None
    if proc.returncode != 0:
        raise BuildError(f"{' '.join(cmd)}\n{proc.stdout}{proc.stderr}")


def write_zip(out: Path, members: dict[str, bytes]) -> None:
    """Write a deterministic zip (fixed dates and modes), atomically."""
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, data in members.items():
            zi = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            zi.compress_type = zipfile.ZIP_DEFLATED
            zi.external_attr = (0o755 if name.endswith((".so", ".dll")) else 0o644) << 16
            zf.writestr(zi, data)
    os.replace(tmp, out)


def up_to_date(out: Path, deps: list[Path]) -> bool:
    if not out.exists():
        return False
    newest = max(p.stat().st_mtime_ns for p in deps)
    return out.stat().st_mtime_ns > newest


def build_fmu(name: str, outdir: Path, force: bool) -> bool:
    """Build OUTDIR/<name>.fmu; False if it was up to date."""
    xml = DESCRIPTIONS / f"{name}.xml"
    model_source = FMUS[name]
    out = outdir / f"{name}.fmu"
    info = describe(xml)
    deps = [xml, Path(__file__).resolve(), *c_sources(model_source, info["version"]), *headers()]
    if not force and up_to_date(out, deps):
        return False
    with tempfile.TemporaryDirectory() as tmp:
        lib = Path(tmp) / f"{info['identifier']}.so"
        compile_library(info, model_source, lib)
        write_zip(out, {
            "modelDescription.xml": xml.read_bytes(),
            f"binaries/{PLATFORM[info['version']]}/{info['identifier']}.so": lib.read_bytes(),
        })
    return True


def dahlquist3_library(outdir: Path) -> bytes:
    with zipfile.ZipFile(outdir / "Dahlquist3.fmu") as zf:
        return zf.read(f"binaries/{PLATFORM[3]}/Dahlquist3.so")


def build_fixture(name: str, outdir: Path, force: bool) -> bool:
    out = outdir / f"{name}.fmu"
    dahlquist = DESCRIPTIONS / "Dahlquist3.xml"
    deps = [Path(__file__).resolve(), outdir / "Dahlquist3.fmu"]
    if name == "missing_function":
        deps += [*c_sources("Dahlquist.c", 3), *headers()]
    if name == "model_exchange_only":
        deps.append(DESCRIPTIONS / "ModelExchangeOnly3.xml")
    if not force and up_to_date(out, deps):
        return False

    if name == "corrupt":  # bytes that are no zip archive (fixed seed: reproducible)
        data = b"NOT-A-ZIP" + random.Random(20240601).randbytes(4096)
        tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
        tmp.write_bytes(data)
        os.replace(tmp, out)
    elif name == "no_model_description":  # a binary, but no modelDescription.xml
        write_zip(out, {f"binaries/{PLATFORM[3]}/Dahlquist3.so": dahlquist3_library(outdir)})
    elif name == "no_linux_binary":  # only a (dummy) Windows binary
        write_zip(out, {
            "modelDescription.xml": dahlquist.read_bytes(),
            "binaries/x86_64-windows/Dahlquist3.dll": b"MZ dummy: not a real DLL\n",
        })
    elif name == "missing_function":  # the library lacks fmi3DoStep
        with tempfile.TemporaryDirectory() as tmp:
            lib = Path(tmp) / "Dahlquist3.so"
            compile_library(describe(dahlquist), "Dahlquist.c", lib, ["-DMIMIC_OMIT_DOSTEP"])
            write_zip(out, {
                "modelDescription.xml": dahlquist.read_bytes(),
                f"binaries/{PLATFORM[3]}/Dahlquist3.so": lib.read_bytes(),
            })
    elif name == "model_exchange_only":  # an FMI 3 description with only <ModelExchange>
        write_zip(out, {
            "modelDescription.xml": (DESCRIPTIONS / "ModelExchangeOnly3.xml").read_bytes(),
            f"binaries/{PLATFORM[3]}/Dahlquist3.so": dahlquist3_library(outdir),
        })
    else:
        raise BuildError(f"unknown fixture {name}")
    return True


def build(outdir: Path, force: bool = False) -> tuple[int, int]:
    """Build everything; returns (built, up to date)."""
    if shutil.which("gcc") is None:
        raise BuildError("gcc not found")
    outdir.mkdir(parents=True, exist_ok=True)
    workers = max(1, min(4, os.cpu_count() or 1))
    with ThreadPoolExecutor(workers) as pool:
        built = list(pool.map(lambda n: build_fmu(n, outdir, force), FMUS))
        built += list(pool.map(lambda n: build_fixture(n, outdir, force), FIXTURES))
    return sum(built), len(built) - sum(built)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("outdir", type=Path)
    parser.add_argument("--force", action="store_true", help="rebuild even if up to date")
    args = parser.parse_args()
    try:
        built, fresh = build(args.outdir, args.force)
    except BuildError as e:
        print(f"build.py: error: {e}", file=sys.stderr)
        return 1
    print(f"build.py: {built + fresh} FMUs in {args.outdir} ({built} built, {fresh} up to date)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
