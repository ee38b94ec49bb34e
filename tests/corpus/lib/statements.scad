// Included inside a module body: these lines become part of that body.
echo("included statements see", size);
cube(size);
