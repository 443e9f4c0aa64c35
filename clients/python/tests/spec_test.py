#!/usr/bin/env python3
"""The Python client against docs/openapi.yaml: its route table (ala/routes.py) and its models
(ala/models.py) must say what the spec says, both ways, so that a change to either alone fails.
Needs PyYAML (Debian: python3-yaml).

    python3 spec_test.py [--spec docs/openapi.yaml] [-v]
"""

import argparse
import dataclasses
import os
import sys
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from ala import models  # noqa: E402
from ala.errors import ApiError  # noqa: E402
from ala.routes import NOT_SENT, NOT_WRAPPED, ROUTES  # noqa: E402

SPEC_PATH = os.path.join(HERE, "..", "..", "..", "docs", "openapi.yaml")
SPEC = None
METHODS = ("get", "put", "post", "delete", "patch", "head", "options")


def resolve(node):
    """A node with its $ref followed (local references only)."""
    while isinstance(node, dict) and "$ref" in node:
        target = SPEC
        for part in node["$ref"].lstrip("#/").split("/"):
            target = target[part]
        node = target
    return node


def schema(path):
    """components/schemas/<path>, where path may go further in ("A/properties/b/items")."""
    return resolve({"$ref": "#/components/schemas/" + path})


def properties(node):
    """(every property, the required ones) of an object schema, through allOf."""
    node = resolve(node)
    props, required = set(node.get("properties", {})), set(node.get("required", []))
    for part in node.get("allOf", []):
        p, r = properties(part)
        props |= p
        required |= r
    return props, required


def operations():
    """{operationId: (METHOD, path, {parameter names but the path's})} of the spec."""
    found = {}
    for path, item in SPEC["paths"].items():
        common = [resolve(p) for p in item.get("parameters", [])]
        for method in METHODS:
            if method not in item:
                continue
            op = item[method]
            params = common + [resolve(p) for p in op.get("parameters", [])]
            names = {p["name"] for p in params if p["in"] != "path"}
            found[op["operationId"]] = (method.upper(), path, names)
    return found


class RoutesTest(unittest.TestCase):
    def test_every_route_of_the_client_is_in_the_spec_as_it_says(self):
        spec = operations()
        for op, (method, path, params) in ROUTES.items():
            with self.subTest(operation=op):
                self.assertIn(op, spec, "the spec has no operation %s" % op)
                self.assertEqual((method, path), spec[op][:2])
                self.assertEqual(set(params), spec[op][2] - set(NOT_SENT),
                                 "%s: the client's parameters are not the spec's" % op)

    def test_every_operation_of_the_spec_is_wrapped_or_left_out_on_purpose(self):
        missing = set(operations()) - set(ROUTES) - set(NOT_WRAPPED)
        self.assertEqual(missing, set(), "operations of the spec the client does not know")
        self.assertEqual(set(NOT_WRAPPED) & set(ROUTES), set())
        self.assertEqual(set(NOT_WRAPPED) - set(operations()), set())
        every_parameter = set().union(*(names for _, _, names in operations().values()))
        self.assertEqual(set(NOT_SENT) - every_parameter, set(), "NOT_SENT names no parameter")


class ModelsTest(unittest.TestCase):
    def test_every_model_has_the_fields_of_its_schema(self):
        for cls in models.MODELS:
            with self.subTest(model=cls.__name__):
                props, required = properties(schema(cls.SCHEMA))
                fields = {f.name: f for f in dataclasses.fields(cls) if f.name != "raw"}
                self.assertEqual(set(fields), props, "%s against schema %s" % (
                    cls.__name__, cls.SCHEMA))
                excused = set(getattr(cls, "REQUIRED_WITH_DEFAULT", ()))
                for name, f in fields.items():
                    has_default = (f.default is not dataclasses.MISSING
                                   or f.default_factory is not dataclasses.MISSING)
                    if name in required and name not in excused:
                        self.assertFalse(has_default, "%s.%s is required by the spec" % (
                            cls.__name__, name))
                    elif name not in required:
                        self.assertTrue(has_default, "%s.%s is optional in the spec" % (
                            cls.__name__, name))

    def test_the_error_has_the_problem_details_of_the_spec(self):
        props, required = properties(schema("Error"))
        self.assertEqual(set(ApiError.FIELDS), props)
        e = ApiError(400, {k: "x" for k in props})
        for k in props:
            self.assertEqual(getattr(e, k), 400 if k == "status" else "x", k)

    def test_the_terminal_statuses_are_the_specs(self):
        self.assertEqual(set(models.Job.TERMINAL),
                         set(schema("EndEvent")["properties"]["status"]["enum"]))
        self.assertTrue(set(models.Job.TERMINAL) < set(schema("Status")["enum"]))


def main():
    global SPEC
    parser = argparse.ArgumentParser()
    parser.add_argument("--spec", default=SPEC_PATH)
    args, rest = parser.parse_known_args()
    with open(args.spec) as f:
        SPEC = yaml.safe_load(f)
    unittest.main(argv=[sys.argv[0]] + rest)


if __name__ == "__main__":
    main()
