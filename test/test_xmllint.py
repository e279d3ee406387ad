# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""package.xml is a valid format 3 manifest that agrees with setup.py.

ament_xmllint validates against the format 3 XSD, which it downloads; that schema cannot be
fetched here. Instead: well-formedness (ElementTree), the structure REP 149 requires, checked
in Python, and catkin_pkg's parser and validator (what colcon-ros and rosdep read the
manifest with).
"""

from __future__ import annotations

import ast
from pathlib import Path
import xml.etree.ElementTree as ET

from catkin_pkg.package import parse_package
import pytest

__all__: list[str] = []

ROOT = Path(__file__).resolve().parents[1]
MANIFEST = ROOT / 'package.xml'
SCHEMA = 'http://download.ros.org/schema/package_format3.xsd'

#: Top-level elements of a format 3 manifest (REP 149), in any order.
ALLOWED = {
    'name', 'version', 'description', 'maintainer', 'license', 'url', 'author',
    'build_depend', 'build_export_depend', 'buildtool_depend', 'buildtool_export_depend',
    'exec_depend', 'depend', 'doc_depend', 'test_depend', 'conflict', 'replace', 'group_depend',
    'member_of_group', 'export',
}
EXEC_DEPENDS = {
    'rclpy', 'sensor_msgs', 'geometry_msgs', 'std_msgs', 'std_srvs', 'rosgraph_msgs',
    'visualization_msgs', 'diagnostic_msgs', 'python3-numpy', 'python3-yaml',
}
TEST_DEPENDS = {
    'ament_copyright', 'ament_flake8', 'ament_pep257', 'ament_xmllint', 'python3-pytest',
}


@pytest.fixture(scope='module')
def root() -> ET.Element:
    """Return the parsed manifest's root element (fails on malformed XML)."""
    return ET.parse(MANIFEST).getroot()


def setup_keywords() -> dict[str, object]:
    """Return the literal keyword arguments of the ``setup()`` call in setup.py."""
    tree = ast.parse((ROOT / 'setup.py').read_text(encoding='utf-8'))
    names = {n.targets[0].id: n.value for n in tree.body
             if isinstance(n, ast.Assign) and isinstance(n.targets[0], ast.Name)}
    call = next(n for n in ast.walk(tree)
                if isinstance(n, ast.Call) and getattr(n.func, 'id', '') == 'setup')
    out = {}
    for kw in call.keywords:
        value = names.get(kw.value.id, kw.value) if isinstance(kw.value, ast.Name) else kw.value
        try:
            out[kw.arg] = ast.literal_eval(value)
        except ValueError:
            continue
    return out


def texts(root: ET.Element, tag: str) -> list[str]:
    """Return the stripped text of every top-level ``tag`` element."""
    return [(e.text or '').strip() for e in root.findall(tag)]


@pytest.mark.linter
@pytest.mark.xmllint
def test_format3_structure(root: ET.Element) -> None:
    """The root, the schema reference and the required, single-valued elements are right."""
    assert root.tag == 'package' and root.get('format') == '3'
    assert f'href="{SCHEMA}"' in MANIFEST.read_text(encoding='utf-8')
    unknown = {child.tag for child in root} - ALLOWED
    assert not unknown, f'elements not in format 3: {sorted(unknown)}'
    for tag in ('name', 'version', 'description'):
        assert len(texts(root, tag)) == 1 and texts(root, tag)[0], f'need exactly one <{tag}>'
    assert texts(root, 'name') == ['neuroarm_ros']
    assert texts(root, 'license') == ['Apache-2.0']
    maintainers = root.findall('maintainer')
    assert maintainers and all(m.get('email') and (m.text or '').strip() for m in maintainers)
    assert texts(root, 'buildtool_depend') == ['ament_python']
    assert [e.text for e in root.findall('export/build_type')] == ['ament_python']


@pytest.mark.linter
@pytest.mark.xmllint
def test_dependencies(root: ET.Element) -> None:
    """Run and test dependencies are declared, each once."""
    for tag, needed in (('exec_depend', EXEC_DEPENDS), ('test_depend', TEST_DEPENDS)):
        declared = texts(root, tag) + texts(root, 'depend')
        assert len(declared) == len(set(declared)), f'duplicate <{tag}>'
        assert needed <= set(declared), f'missing <{tag}>: {sorted(needed - set(declared))}'


@pytest.mark.linter
@pytest.mark.xmllint
def test_catkin_pkg_validates() -> None:
    """catkin_pkg parses and validates the manifest without warnings."""
    warnings: list[str] = []
    package = parse_package(str(MANIFEST), warnings=warnings)
    package.validate(warnings=warnings)
    assert package.package_format == 3
    assert package.get_build_type() == 'ament_python'
    assert not warnings, warnings


@pytest.mark.linter
@pytest.mark.xmllint
def test_agrees_with_setup_py(root: ET.Element) -> None:
    """Name, version and license in package.xml and setup.py are the same."""
    kw = setup_keywords()
    assert kw['name'] == texts(root, 'name')[0]
    assert kw['version'] == texts(root, 'version')[0]
    assert kw['license'] == texts(root, 'license')[0]
