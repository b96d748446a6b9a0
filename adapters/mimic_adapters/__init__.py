"""Adapters that expose simulators as mimic units, and the entry point that serves a Python
unit of a system file over Zenoh (started by the master for ``kind = "python"`` units, or by
hand on another host)::

    python -m mimic_adapters serve SYSTEM.toml --unit NAME
"""
