string key # what to label this value when viewing
string value # a value to track over time
