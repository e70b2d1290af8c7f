# expect: 1:1 the scene is empty
# schema: not-yaml
# found by the fuzzer: yaml-cpp 0.7 reports endless empty documents for this text; the node count of the
# memory check looped on them (physim validate hung) until it read the first document only
    , 0, 2]
