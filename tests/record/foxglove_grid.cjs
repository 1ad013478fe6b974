// Foxglove's own foxglove.Grid (and the types it uses), parsed by protobufjs from
// @foxglove/schemas' generateProto text: the reference that the independent recording
// check compares the file's schema with (tests/record/check_mcap.mjs) and from which the
// Python tools' fixture writes its grids (tests/tools/mcap_node.js). The caller passes
// the npm modules, resolved from the build tree's npm folder.
"use strict";

const kTypes = ["Vector3", "Quaternion", "Pose", "Vector2", "PackedElementField", "Grid"];

function foxgloveRoot(protobuf, schemas) {
  const root = new protobuf.Root();
  root.addJSON(protobuf.common["google/protobuf/timestamp.proto"].nested);
  const enums = Object.values(schemas.foxgloveEnumSchemas);
  for (const n of kTypes)
    protobuf.parse(schemas.generateProto(schemas.foxgloveMessageSchemas[n], enums.filter((e) => e.parentSchemaName === n)),
                   root, { keepCase: true });
  root.resolveAll();
  return root;
}

module.exports = { foxgloveRoot };
