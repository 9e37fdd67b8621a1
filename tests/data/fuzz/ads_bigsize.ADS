HUGE

State size (State set will be (0,1....,size-1)):
1999999999

Marker states:

Vocal states:

Transitions:
0 1 1
