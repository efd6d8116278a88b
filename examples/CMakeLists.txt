# Examples: closed-loop runs linking the headers.
