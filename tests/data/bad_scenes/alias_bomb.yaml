# expect: 5:20 nodes through aliases (*name), 2 per byte of text: an alias bomb
# schema: reject
# nested aliases: 10^4 nodes from a few hundred bytes ("billion laughs")
duration: 1.0
a: &a [x, x, x, x, x, x, x, x, x, x]
b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
d: [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
