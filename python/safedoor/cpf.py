"""Deployment files written from Python, in the Orocos cpf format that safedoor.Deployment.load and safedoor-deploy
read (docs/architecture.md): a component's <struct> and a <properties> file around such structs."""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import escape

_CPF_TYPES = {bool: "boolean", int: "long", float: "double", str: "string", Path: "string"}


def simple(name: str, value: bool | int | float | str | Path) -> str:
    """A <simple> holding `value`, its cpf type that of the Python value."""
    text = str(int(value)) if isinstance(value, bool) else escape(str(value))
    return f'<simple name="{name}" type="{_CPF_TYPES[type(value)]}"><value>{text}</value></simple>'


def component(name: str, type_: str, activity: str, activity_fields: dict, properties: dict,
              ports: dict | None = None) -> str:
    """The <struct> of component `name` of type `type_`: an `activity` with its fields, configured and started by
    the deployer (AutoConf, AutoStart), its `properties`, and `ports` (port name -> connection name)."""
    def bag(title: str, items: dict, kind: str = "PropertyBag") -> list[str]:
        return [f'  <struct name="{title}" type="{kind}">', *(f"    {simple(k, v)}" for k, v in items.items()),
                "  </struct>"]

    lines = [f'<struct name="{name}" type="{type_}">', *bag("Activity", activity_fields, activity),
             f'  {simple("AutoConf", True)}', f'  {simple("AutoStart", True)}', *bag("Properties", properties)]
    if ports:
        lines += bag("Ports", ports)
    return "\n".join([*lines, "</struct>"])


def properties_file(*elements: str, comment: str = "") -> str:
    """A cpf file holding `elements` (component structs, Includes, Imports), with an XML comment first if given."""
    head = ['<?xml version="1.0" encoding="UTF-8"?>', *([f"<!-- {escape(comment)} -->"] if comment else []),
            "<properties>"]
    body = ("\n".join("  " + line for line in e.splitlines()) for e in elements)
    return "\n".join([*head, *body, "</properties>", ""])
