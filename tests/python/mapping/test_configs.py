# SPDX-License-Identifier: Apache-2.0
"""The map, orchard and metric configs: keyword construction over the C++ defaults, nested
configs by object or dict, errors that name the setting, and a repr that lists (and rebuilds)
every attribute."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import agronav

CONFIGS: list[type[Any]] = [
    agronav.MapConfig,
    agronav.GroundConfig,
    agronav.TrunkDetectorConfig,
    agronav.RowFitConfig,
    agronav.GridConfig,
    agronav.GraphConfig,
    agronav.PoleConfig,
    agronav.OrchardSpec,
    agronav.OrchardBlockSpec,
    agronav.PathMetricsConfig,
]


def attributes(cls: type[Any]) -> list[str]:
    """The read-write attributes of a bound class, in binding order."""
    return [
        n
        for n, v in vars(cls).items()
        if isinstance(v, property) and v.fset is not None and not n.startswith("_")
    ]


def changed(value: Any) -> Any:
    """A value of the same type that differs from `value`, or None for a compound one."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 3
    if isinstance(value, float):
        return value * 1.5 + 0.25
    return None


def _array(obj: Any, shape: tuple[int, ...] | None = None, dtype: Any = None) -> np.ndarray:
    """numpy's `array(...)` repr back into an array (an empty one shows its shape)."""
    a = np.array(obj, dtype=dtype)
    return a.reshape(shape) if shape is not None else a


def rebuild(text: str) -> Any:
    """eval() of a repr with the agronav names in scope."""
    return eval(text, {**vars(agronav), "array": _array, "float64": np.float64})


@pytest.mark.parametrize("cls", CONFIGS, ids=lambda c: c.__name__)
def test_each_scalar_attribute_is_a_keyword(cls: type[Any]) -> None:
    default = cls()
    names = attributes(cls)
    assert len(names) >= 3
    scalars = [n for n in names if changed(getattr(default, n)) is not None]
    assert scalars or cls is agronav.MapConfig
    for name in scalars:
        new = changed(getattr(default, name))
        c = cls(**{name: new})
        assert getattr(c, name) == new, name
        for other in names:
            if other != name:
                assert repr(getattr(c, other)) == repr(getattr(default, other)), (name, other)
        assert f"{name}={new!r}" in repr(c)


@pytest.mark.parametrize("cls", CONFIGS, ids=lambda c: c.__name__)
def test_repr_lists_every_attribute_and_rebuilds_the_config(cls: type[Any]) -> None:
    default = cls()
    text = repr(default)
    assert text.startswith(cls.__name__ + "(") and text.endswith(")")
    for name in attributes(cls):
        assert f"{name}=" in text, name
    assert repr(rebuild(text)) == text
    # Every scalar changed at once: the repr still rebuilds the same settings.
    settings = {n: changed(getattr(default, n)) for n in attributes(cls)}
    c = cls(**{n: v for n, v in settings.items() if v is not None})
    assert repr(rebuild(repr(c))) == repr(c)
    assert repr(c) != text or cls is agronav.MapConfig


@pytest.mark.parametrize("cls", CONFIGS, ids=lambda c: c.__name__)
def test_unknown_or_mistyped_settings_raise_value_error_naming_them(cls: type[Any]) -> None:
    first = attributes(cls)[0]
    with pytest.raises(ValueError, match=rf"{cls.__name__}: unknown setting '{first}x'") as e:
        cls(**{first + "x": 1})
    assert f"did you mean '{first}'" in str(e.value)
    with pytest.raises(ValueError, match=rf"{cls.__name__}\.{first}: cannot take"):
        cls(**{first: object()})


def test_map_config_takes_nested_configs_as_objects_or_dicts() -> None:
    c = agronav.MapConfig(
        trunks={"voxel_m": 0.03, "ground": {"cell_m": 2.5}},
        grid=agronav.GridConfig(resolution_m=0.2),
        graph={"d_node_m": 3.5, "driving_region": [[0, 0], [50, 0], [50, 30], [0, 30]]},
    )
    defaults = agronav.MapConfig()
    assert c.trunks.voxel_m == 0.03 and c.trunks.ground.cell_m == 2.5
    assert c.trunks.band_max_m == defaults.trunks.band_max_m
    assert c.trunks.ground.max_slope == defaults.trunks.ground.max_slope
    assert c.grid.resolution_m == 0.2 and c.grid.d_max_m == defaults.grid.d_max_m
    assert c.graph.d_node_m == 3.5 and c.graph.driving_region.shape == (4, 2)
    assert repr(c.rows) == repr(defaults.rows) and repr(c.poles) == repr(defaults.poles)
    # The C++ YAML side reads the same settings back.
    back = agronav.MapConfig.from_yaml(c.to_yaml())
    assert repr(back) == repr(c)
    assert repr(rebuild(repr(c))) == repr(c)
    with pytest.raises(ValueError, match=r"MapConfig\.trunks\.ground: unknown setting 'cel_m'"):
        agronav.MapConfig(trunks={"ground": {"cel_m": 1.0}})
    with pytest.raises(ValueError, match="driving_region"):
        agronav.MapConfig(graph={"driving_region": [1.0, 2.0, 3.0]})


def test_orchard_spec_keywords_drive_the_simulation() -> None:
    block = agronav.OrchardBlockSpec(rows=3, trees_per_row=6, origin_m=[5.0, -2.0])
    assert list(block.origin_m) == [5.0, -2.0]
    spec = agronav.OrchardSpec(blocks=[block], density=1.0, seed=11, point_spacing_m=0.1)
    assert len(spec.blocks) == 1 and spec.blocks[0].trees_per_row == 6
    truth = agronav.simulate_orchard(spec).truth
    assert len(truth.rows) == 3 and len(truth.trees) == 18
    assert truth.trees[:, 0].min() == pytest.approx(5.0, abs=0.5)
    assert repr(rebuild(repr(spec))) == repr(spec)


# Each section of the map config YAML, the class of its config and where it sits in MapConfig.
SECTIONS: dict[str, tuple[type[Any], tuple[str, ...]]] = {
    "ground": (agronav.GroundConfig, ("trunks", "ground")),
    "trunks": (agronav.TrunkDetectorConfig, ("trunks",)),
    "rows": (agronav.RowFitConfig, ("rows",)),
    "grid": (agronav.GridConfig, ("grid",)),
    "graph": (agronav.GraphConfig, ("graph",)),
    "poles": (agronav.PoleConfig, ("poles",)),
}


def yaml_keys(text: str) -> dict[str, list[str]]:
    """The keys of each section of dump_config's YAML, in order."""
    keys: dict[str, list[str]] = {}
    section = ""
    for line in text.splitlines():
        if not line or line.startswith("#"):
            continue
        if not line.startswith(" "):
            section = line.rstrip(":")
            keys[section] = []
        else:
            keys[section].append(line.strip().split(":")[0])
    return keys


def test_python_attributes_are_the_yaml_keys_in_the_same_order() -> None:
    # One table per config names both: the same names, in the same order, the same docs.
    keys = yaml_keys(agronav.dump_config())
    assert list(keys) == list(SECTIONS)
    for section, (cls, _) in SECTIONS.items():
        nested = [n for n in attributes(cls) if n in SECTIONS]
        assert [n for n in attributes(cls) if n not in nested] == keys[section], section
        for name in attributes(cls):
            assert len(getattr(cls, name).__doc__ or "") > 10, f"{cls.__name__}.{name}"
    assert attributes(agronav.MapConfig) == ["trunks", "rows", "grid", "graph", "poles"]


def nudged(value: Any) -> Any:
    """A value near `value` (inside every range of the map configs) that differs from it."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, float):
        return 1.0 / 3.0 if value == 0 else value * 8 / 7
    return None


@pytest.mark.parametrize("section", list(SECTIONS))
def test_keyword_construction_of_each_key_survives_the_yaml(section: str) -> None:
    cls, where = SECTIONS[section]
    default = cls()
    keys = yaml_keys(agronav.dump_config())[section]
    for name in keys:
        value = nudged(getattr(default, name))
        if value is None:  # the polygon
            value = [[0.5, 1.0 / 3.0], [-7.25, 2.0], [3.0, -0.125]]
        setting: Any = cls(**{name: value})
        for part in reversed(where[1:]):  # trunks.ground as a dict around its config
            setting = {part: setting}
        c = agronav.MapConfig(**{where[0]: setting})
        target: Any = c
        for part in where:
            target = getattr(target, part)
        assert repr(getattr(target, name)) == repr(getattr(cls(**{name: value}), name))
        back = agronav.MapConfig.from_yaml(c.to_yaml(), source=f"{section}.{name}")
        assert repr(back) == repr(c), f"{section}.{name}"
        assert repr(rebuild(repr(back))) == repr(c), f"{section}.{name}"
        assert f"  {name}: " in c.to_yaml()
        changed_lines = set(c.to_yaml().splitlines()) - set(agronav.dump_config().splitlines())
        assert len(changed_lines) == 1 and name in changed_lines.pop(), f"{section}.{name}"


def test_a_nested_config_by_keyword_is_printed_and_dumped() -> None:
    c = agronav.MapConfig(grid=agronav.GridConfig(resolution_m=0.1))
    assert c.grid.resolution_m == 0.1
    assert "grid=GridConfig(resolution_m=0.1, " in repr(c)
    assert "  resolution_m: 0.1\n" in c.to_yaml()
    assert repr(rebuild(repr(c))) == repr(c)
